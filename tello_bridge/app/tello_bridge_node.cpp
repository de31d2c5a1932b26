#include "tello_bridge_node.hpp"

#include "flock/common/app/clock.hpp"

#include <algorithm>
#include <cmath>

namespace flock::tellonode {
namespace {

double yaw_from(const msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

}  // namespace

std::expected<std::unique_ptr<TelloBridgeNode>, std::string> TelloBridgeNode::create(
    const dds::ParticipantOptions& dds_options, const config::Preset& preset, TelloBridgeOptions options) {
  auto driver = tello::TelloDriver::create(options.driver);
  if (!driver) return std::unexpected(driver.error());
  std::unique_ptr<TelloBridgeNode> self(new TelloBridgeNode(std::move(options), std::move(*driver)));
  self->driver_.start(app::mono_now_s());  // `command` to every drone, before DDS (the hover follows its ok)
  tello::HoverWatchdogConfig wd;
  wd.local_ip = self->options_.driver.local_ip;
  wd.stall_after_s = self->options_.stall_hover_s;
  for (int id : self->driver_.vehicle_ids()) {
    self->vehicles_[id] = Vehicle{};
    self->own_ids_.insert(static_cast<std::uint32_t>(id));
    wd.drones.push_back(self->driver_.status(id)->endpoint);
  }
  auto watchdog = tello::HoverWatchdog::create(std::move(wd));
  if (!watchdog) return std::unexpected(watchdog.error());
  self->watchdog_ = std::move(*watchdog);
  self->watchdog_->start();

  auto participant = dds::Participant::create(dds_options);
  if (!participant) return std::unexpected(participant.error().message);
  self->participant_ = std::move(*participant);
  auto status = self->participant_->make_writer<msg::VehicleStatus>();
  if (!status) return std::unexpected(status.error().message);
  self->status_writer_ = *status;

  TelloBridgeNode* raw = self.get();
  dds::ReaderCallbacks<msg::MocapPose> pose_cb;
  pose_cb.on_sample = [raw](const msg::MocapPose& p, const auto&) {
    if (!p.tracking_valid() || !raw->own_ids_.contains(p.id())) return;
    if (dds::validate(p, raw->limits_)) return;  // counted by the agents; a bad yaw never flies
    const double yaw = yaw_from(p.orientation());
    if (!std::isfinite(yaw)) return;
    std::lock_guard lock(raw->mutex_);
    raw->yaw_[p.id()] = PoseYaw{yaw, app::mono_now_s()};
  };
  if (auto r = self->participant_->make_reader<msg::MocapPose>(pose_cb); !r) return std::unexpected(r.error().message);
  dds::ReaderCallbacks<msg::VelocityCommand> cmd_cb;
  cmd_cb.on_sample = [raw](const msg::VelocityCommand& c, const auto&) {
    if (!raw->own_ids_.contains(c.id())) return;  // another bridge's vehicle, or a bad id
    raw->enqueue(c);
  };
  cmd_cb.on_rejected = [raw](std::uint32_t id, const dds::Rejection& r) {
    if (raw->own_ids_.contains(id)) raw->rejects_->reject("velocity_command", id, r);
  };
  if (auto r = self->participant_->make_reader<msg::VelocityCommand>(
          cmd_cb, dds::with_deadline(3.0 * preset.mrf.period_s));
      !r) {
    return std::unexpected(r.error().message);
  }
  dds::ReaderCallbacks<msg::MissionCommand> mission_cb;
  mission_cb.on_sample = [raw](const msg::MissionCommand& m, const auto& info) {
    if (auto bad = dds::validate(m, raw->limits_)) {
      raw->rejects_->reject("mission_command", m.target_id(), *bad);
      return;
    }
    std::lock_guard lock(raw->mutex_);
    if (raw->mission_gate_.admit(m, info, *raw->log_)) raw->enqueue_locked(m);
  };
  dds::EndpointOptions no_history;
  no_history.volatile_durability = true;
  if (auto r = self->participant_->make_reader<msg::MissionCommand>(mission_cb, no_history); !r) {
    return std::unexpected(r.error().message);
  }
  for (const auto& d : self->options_.driver.drones) {
    self->log_->info("vehicle {} -> Tello {}:{}", d.vehicle_id, d.ip, d.port.value_or(self->options_.driver.tello_port));
  }
  self->log_->info("state on port {}, speed {} cm/s, hover after {:.2f} s, land after {:.2f} s",
                   self->driver_.state_endpoint().port, self->driver_.rc_scale().speed_cm_s,
                   self->options_.driver.link.hover_after_s, self->options_.driver.link.land_after_s);
  return self;
}

TelloBridgeNode::TelloBridgeNode(TelloBridgeOptions options, tello::TelloDriver driver)
    : options_(std::move(options)),
      driver_(std::move(driver)),
      log_(app::make_logger("tello_bridge")),
      rejects_(std::make_unique<dds::RejectLog>(log_)) {}

TelloBridgeNode::~TelloBridgeNode() {
  dds::close_and_reset(participant_);
  watchdog_.reset();
}

void TelloBridgeNode::enqueue(Inbox item) {
  std::lock_guard lock(mutex_);
  enqueue_locked(std::move(item));
}

void TelloBridgeNode::enqueue_locked(Inbox item) {
  if (inbox_.size() >= kMaxInbox) {
    const auto oldest_velocity = std::find_if(inbox_.begin(), inbox_.end(), [](const Inbox& i) {
      return std::holds_alternative<msg::VelocityCommand>(i);
    });
    ++inbox_dropped_;
    if (oldest_velocity != inbox_.end()) {
      inbox_.erase(oldest_velocity);
    } else if (std::holds_alternative<msg::VelocityCommand>(item)) {
      return;  // a full inbox of missions: the new velocity command goes
    } else {
      inbox_.pop_front();
    }
  }
  inbox_.push_back(std::move(item));
}

void TelloBridgeNode::apply(const msg::VelocityCommand& c, double now_s) {
  const int id = static_cast<int>(c.id());
  const auto v = vehicles_.find(id);
  if (auto bad = dds::validate(c, limits_)) {
    rejects_->reject("velocity_command", c.id(), *bad);
    if (v != vehicles_.end() && !v->second.emergency_latched) driver_.set_rc(id, tello::kRcHover, now_s);  // fail closed
    return;
  }
  if (v == vehicles_.end()) return;  // another bridge's vehicle
  ++v->second.commands;
  const bool obey_emergency = v->second.arming.obey_emergency_command(c.mode());
  if (c.mode() == msg::MODE_EMERGENCY && !obey_emergency) return;  // sent before the TAKEOFF took effect
  if (c.mode() == msg::MODE_EMERGENCY) {
    if (!v->second.emergency_latched) {
      log_->warn("vehicle {}: EMERGENCY command: motors off", id);
      driver_.request(id, tello::Mission::emergency, now_s);
      v->second.emergency_latched = true;
    }
    return;
  }
  if (c.mode() == msg::MODE_LANDING || c.mode() == msg::MODE_LANDED) {
    if (!v->second.land_requested) {
      log_->info("vehicle {}: agent is landing: land", id);
      driver_.request(id, tello::Mission::land, now_s);
      v->second.land_requested = true;
    }
    return;
  }
  if (v->second.emergency_latched) return;
  v->second.land_requested = false;
  std::optional<PoseYaw> yaw;
  {
    std::lock_guard lock(mutex_);
    if (const auto it = yaw_.find(c.id()); it != yaw_.end()) yaw = it->second;
  }
  if (!yaw || now_s - yaw->received_s > options_.pose_timeout_s) {
    if (limiter_.allow("yaw." + std::to_string(id))) {
      log_->warn("vehicle {}: no fresh pose for its yaw: hovering", id);
    }
    driver_.set_rc(id, tello::kRcHover, now_s);
    return;
  }
  const auto& vel = c.velocity_enu_mps();
  driver_.set_velocity(id, tello::WorldVelocity{vel.x(), vel.y(), vel.z(), c.yaw_rate_radps()}, yaw->yaw_enu_rad,
                       now_s);
}

void TelloBridgeNode::apply(const msg::MissionCommand& m, double now_s) {
  const int target = static_cast<int>(m.target_id());
  if (target != 0 && !vehicles_.contains(target)) return;
  auto each = [&](auto&& f) {
    for (auto& [id, v] : vehicles_) {
      if (target == 0 || id == target) f(id, v);
    }
  };
  switch (m.kind()) {
    case msg::MISSION_TAKEOFF:
      each([&](int id, Vehicle& v) {
        v.emergency_latched = false;
        v.land_requested = false;
        v.arming.on_takeoff();
        log_->info("vehicle {}: takeoff", id);
        driver_.request(id, tello::Mission::takeoff, now_s);
      });
      break;
    case msg::MISSION_LAND:
      each([&](int id, Vehicle& v) {
        v.land_requested = true;
        log_->info("vehicle {}: land (mission)", id);
        driver_.request(id, tello::Mission::land, now_s);
      });
      break;
    case msg::MISSION_EMERGENCY_STOP:
      each([&](int id, Vehicle& v) {
        v.emergency_latched = true;
        log_->warn("vehicle {}: EMERGENCY_STOP: motors off", id);
        driver_.request(id, tello::Mission::emergency, now_s);
      });
      break;
    default:
      break;
  }
}

void TelloBridgeNode::log_events() {
  for (const auto& e : driver_.take_events()) {
    using K = tello::LinkEventKind;
    const auto kind = tello::to_string(e.event.kind);
    switch (e.event.kind) {
      case K::command_error:
      case K::command_timeout:
      case K::watchdog_hover:
      case K::watchdog_land:
        log_->warn("vehicle {}: {} '{}' {}", e.vehicle_id, kind, e.event.command, e.event.detail);
        break;
      case K::handshake_failed:
      case K::unexpected_reply:
        if (limiter_.allow(std::string(kind) + std::to_string(e.vehicle_id))) {
          log_->warn("vehicle {}: {} '{}' {}", e.vehicle_id, kind, e.event.command, e.event.detail);
        }
        break;
      default:
        log_->info("vehicle {}: {} '{}'", e.vehicle_id, kind, e.event.command);
        break;
    }
  }
}

void TelloBridgeNode::arm_watchdog() {
  for (int id : driver_.vehicle_ids()) {
    const tello::DroneStatus* st = driver_.status(id);
    if (st != nullptr && st->command_acknowledged) (void)watchdog_->arm(st->endpoint);
  }
}

void TelloBridgeNode::publish_status(double now_s) {
  if (now_s - last_status_s_ < options_.status_period_s) return;
  last_status_s_ = now_s;
  for (const auto& [id, v] : vehicles_) {
    const tello::DroneStatus* st = driver_.status(id);
    if (st == nullptr) continue;
    const auto recent = [&](const std::optional<double>& t) { return t && now_s - *t <= options_.link_timeout_s; };
    msg::VehicleStatus s;
    s.id(static_cast<std::uint32_t>(id));
    s.stamp_ns(app::wall_now_ns());
    s.battery_pct(st->last_state ? static_cast<double>(st->last_state->battery_pct) : -1.0);
    s.link_ok(st->phase == tello::LinkPhase::ready && (recent(st->last_reply_s) || recent(st->last_state_s)));
    s.flying(st->flight == tello::FlightState::flying || st->flight == tello::FlightState::taking_off ||
             st->flight == tello::FlightState::landing);
    std::string state = std::string(tello::to_string(st->phase)) + "/" + std::string(tello::to_string(st->flight));
    if (state.size() > 32) state.resize(32);
    s.bridge_state(state);
    s.commands_received(v.commands);
    (void)status_writer_.write(s);
  }
}

void TelloBridgeNode::shutdown() {
  const double now_s = app::mono_now_s();
  for (const auto& [id, v] : vehicles_) {
    const auto* st = driver_.status(id);
    if (st != nullptr && (st->flight == tello::FlightState::flying || st->flight == tello::FlightState::taking_off)) {
      log_->warn("vehicle {}: bridge stopping: land", id);
      driver_.request(id, tello::Mission::land, now_s);
    }
  }
  const double end_s = now_s + options_.shutdown_flush_s;
  while (app::mono_now_s() < end_s) {
    (void)driver_.poll(app::mono_now_s(), 10);
    arm_watchdog();
    watchdog_->feed();
  }
  log_events();
}

int TelloBridgeNode::run(app::StopSignal& stop) {
  const auto systemd_watchdog_s = app::sd_watchdog_period_s();
  if (systemd_watchdog_s) log_->info("systemd watchdog: {:.2f} s, fed by the loop", *systemd_watchdog_s);
  (void)app::sd_notify("READY=1");
  double last_sd_feed_s = 0.0;
  while (!stop.stopped()) {
    watchdog_->feed();
    std::deque<Inbox> pending;
    std::uint64_t dropped = 0;
    {
      std::lock_guard lock(mutex_);
      pending.swap(inbox_);
      dropped = inbox_dropped_;
    }
    if (dropped != inbox_dropped_logged_ && limiter_.allow("inbox")) {
      log_->warn("inbox full: {} samples dropped so far (more than {} queued)", dropped, kMaxInbox);
      inbox_dropped_logged_ = dropped;
    }
    if (systemd_watchdog_s && app::mono_now_s() - last_sd_feed_s >= 0.5 * *systemd_watchdog_s) {
      last_sd_feed_s = app::mono_now_s();
      (void)app::sd_notify("WATCHDOG=1");
    }
    const double now_s = app::mono_now_s();
    for (const auto& item : pending) std::visit([&](const auto& sample) { apply(sample, now_s); }, item);
    if (auto polled = driver_.poll(app::mono_now_s(), 5); !polled && limiter_.allow("socket")) {
      log_->error("Tello socket: {}", polled.error().message);
    }
    arm_watchdog();
    log_events();
    publish_status(app::mono_now_s());
  }
  (void)app::sd_notify("STOPPING=1");
  shutdown();
  watchdog_.reset();  // stopped on purpose: no hover after the goodbye `land`
  return 0;
}

}  // namespace flock::tellonode
