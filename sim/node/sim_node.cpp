#include "sim_node.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/dds/convert.hpp"
#include "flock/common/number_parse.hpp"

#include <flock/common/flight_setup.hpp>

#include <cmath>
#include <thread>

namespace flock::simnode {

using app::mono_now_s;
using app::wall_now_ns;

std::expected<std::pair<int, double>, std::string> parse_drop_pose(const std::string& text) {
  const auto at = text.find('@');
  if (at == std::string::npos) return std::unexpected("--drop-pose '" + text + "': expected ID@SECONDS");
  auto id = parse::vehicle_id(std::string_view(text).substr(0, at), "ID");
  if (!id) return std::unexpected("--drop-pose '" + text + "': " + id.error());
  auto t_s = parse::double_in(std::string_view(text).substr(at + 1), "SECONDS", 0.0, 1e6);
  if (!t_s) return std::unexpected("--drop-pose '" + text + "': " + t_s.error());
  return std::pair{*id, *t_s};
}

SimNode::SimNode(const config::Preset& preset, SimOptions options)
    : preset_(preset),
      options_(std::move(options)),
      log_(app::make_logger("sim")),
      rejects_(log_),
      status_(options_.status_file),
      pose_to_command_us_(app::periodic_latency_histogram(preset.mrf.period_s)) {}

SimNode::~SimNode() { dds::close_and_reset(participant_); }

std::expected<std::unique_ptr<SimNode>, std::string> SimNode::create(const dds::ParticipantOptions& dds,
                                                                     const config::Preset& preset,
                                                                     const SimOptions& options) {
  if (options.vehicles < 1 || options.vehicles > 254) {
    return std::unexpected("--vehicles must be within 1..254");
  }
  config::Preset p = preset;
  p.scenario.vehicles = options.vehicles;
  auto starts = config::start_positions(p, options.seed);
  if (!starts) return std::unexpected(starts.error());

  std::unique_ptr<SimNode> self(new SimNode(p, options));
  for (int i = 0; i < options.vehicles; ++i) {
    auto model = sim::make_vehicle_model(p.vehicle, options.seed * 1000u + static_cast<unsigned>(i));
    if (!model) return std::unexpected("vehicle model: " + model.error().field + ": " + model.error().message);
    (*model)->reset((*starts)[static_cast<std::size_t>(i)], core::Vec3::Zero());
    Vehicle v;
    v.id = i + 1;
    v.model = std::move(*model);
    self->vehicles_.push_back(std::move(v));
  }

  auto participant = dds::Participant::create(dds);
  if (!participant) return std::unexpected(participant.error().message);
  self->participant_ = std::move(*participant);
  const double period = 1.0 / self->pose_rate_hz();
  const double control_deadline_s = 3.0 * p.mrf.period_s;

  self->pose_writers_.emplace(*self->participant_, p.cells, dds::with_deadline(3.0 * period));
  self->log_->info("{}", dds::describe_spatial(p.cells, dds.naming()));
  auto status = self->participant_->make_writer<msg::VehicleStatus>();
  if (!status) return std::unexpected(status.error().message);
  self->status_writer_ = *status;

  SimNode* raw = self.get();
  dds::ReaderCallbacks<msg::VelocityCommand> cmd_cb;
  cmd_cb.on_sample = [raw](const msg::VelocityCommand& c, const auto&) { raw->on_command(c); };
  cmd_cb.on_rejected = [raw](std::uint32_t id, const dds::Rejection& r) { raw->rejects_.reject("velocity_command", id, r); };
  cmd_cb.on_deadline_missed = [raw](const auto& s) {
    std::lock_guard lock(raw->mutex_);
    raw->deadline_misses_ += static_cast<std::uint64_t>(s.total_count_change);
  };
  if (auto r = self->participant_->make_reader<msg::VelocityCommand>(cmd_cb, dds::with_deadline(control_deadline_s));
      !r) {
    return std::unexpected(r.error().message);
  }
  dds::ReaderCallbacks<msg::MissionCommand> mission_cb;
  mission_cb.on_sample = [raw](const msg::MissionCommand& m, const auto& info) { raw->on_mission(m, info); };
  if (auto r = self->participant_->make_reader<msg::MissionCommand>(mission_cb); !r) {
    return std::unexpected(r.error().message);
  }
  self->log_->info("{} vehicles ({} model), poses at {:.1f} Hz, seed {}", options.vehicles, p.vehicle.kind,
                   self->pose_rate_hz(), options.seed);
  return self;
}

double SimNode::pose_rate_hz() const {
  return options_.pose_rate_hz > 0 ? options_.pose_rate_hz : 1.0 / preset_.mrf.period_s;
}

void SimNode::on_command(const msg::VelocityCommand& c) {
  const double now = mono_now_s();
  if (auto bad = dds::validate(c, limits_)) {
    rejects_.reject("velocity_command", c.id(), *bad);
    std::lock_guard lock(mutex_);
    if (c.id() >= 1 && c.id() <= vehicles_.size()) {  // fail closed: that vehicle hovers
      Vehicle& v = vehicles_[c.id() - 1];
      v.last_command = msg::VelocityCommand{};
      v.last_command.id(c.id());
      v.last_command.mode(msg::MODE_HOLD);
      v.command_rx_s = now;
    }
    return;
  }
  const std::int64_t rx_ns = wall_now_ns();
  std::lock_guard lock(mutex_);
  command_transport_us_.add(static_cast<double>(rx_ns - c.stamp_ns()) * 1e-3);
  if (c.pose_stamp_ns() > 0) pose_to_command_us_.add(static_cast<double>(rx_ns - c.pose_stamp_ns()) * 1e-3);
  if (c.id() > vehicles_.size()) {
    rejects_.reject("velocity_command", c.id(),
                    {dds::RejectReason::kBadId, "no such vehicle in this sim"});
    return;
  }
  Vehicle& v = vehicles_[c.id() - 1];
  const bool obey_emergency = v.arming.obey_emergency_command(c.mode());
  if (c.mode() == msg::MODE_EMERGENCY && !obey_emergency) {  // sent before the TAKEOFF took effect
    ++v.emergency_ignored;
    return;
  }
  if (c.mode() == msg::MODE_EMERGENCY && !v.motors_off) {
    log_->warn("vehicle {}: EMERGENCY command, motors off", v.id);
    v.motors_off = true;
  }
  v.last_command = c;
  v.command_rx_s = now;
  ++v.commands;
}

void SimNode::on_mission(const msg::MissionCommand& m, const eprosima::fastdds::dds::SampleInfo& info) {
  if (auto bad = dds::validate(m, limits_)) {
    rejects_.reject("mission_command", m.target_id(), *bad);
    return;
  }
  const double now = mono_now_s();
  std::lock_guard lock(mutex_);
  if (!mission_gate_.admit(m, info, *log_)) return;
  auto applies = [&](const Vehicle& v) { return m.target_id() == 0 || m.target_id() == static_cast<unsigned>(v.id); };
  switch (m.kind()) {
    case msg::MISSION_EMERGENCY_STOP: {
      const double latency_ms = static_cast<double>(wall_now_ns() - m.stamp_ns()) * 1e-6;
      for (auto& v : vehicles_) {
        if (!applies(v)) continue;
        v.motors_off = true;
      }
      ++estops_;
      estop_latency_ms_max_ = std::max(estop_latency_ms_max_, latency_ms);
      log_->warn("EMERGENCY_STOP for {} received {:.1f} ms after it was sent: motors off",
                 m.target_id() == 0 ? std::string("all") : "vehicle " + std::to_string(m.target_id()), latency_ms);
      status_.event(static_cast<double>(wall_now_ns()) * 1e-9, "emergency stop applied");
      break;
    }
    case msg::MISSION_TAKEOFF:
      for (auto& v : vehicles_) {
        if (!applies(v) || !(v.motors_off || v.landed)) continue;
        v.motors_off = false;
        v.landed = false;
        core::Vec3 p = v.model->position_m();
        p.z() = preset_.scenario.altitude_m;
        v.model->reset(p, core::Vec3::Zero());
        v.arming.on_takeoff();
        log_->info("vehicle {}: takeoff", v.id);
      }
      break;
    case msg::MISSION_START:
      if (!start_s_) {
        start_s_ = now;
        log_->info("START received: scenario clock runs");
      }
      break;
    default:
      break;
  }
}

void SimNode::step(double now_s, double dt_s) {
  const auto& fs = preset_.failsafe;
  for (auto& v : vehicles_) {
    core::Vec3 cmd = core::Vec3::Zero();
    const bool fresh = v.command_rx_s && now_s - *v.command_rx_s <= fs.command_timeout_s;
    const msg::Mode mode = fresh ? v.last_command.mode() : msg::MODE_WAITING;
    if (v.motors_off) {
      core::Vec3 p = v.model->position_m();
      if (!v.landed) {
        p.z() = 0.0;
        v.model->reset(p, core::Vec3::Zero());
        v.landed = true;
        status_.event(static_cast<double>(wall_now_ns()) * 1e-9,
                      "vehicle " + std::to_string(v.id) + " motors off");
      }
      continue;
    }
    if (v.landed) continue;
    const bool abandoned = v.command_rx_s && now_s - *v.command_rx_s > options_.land_after_no_command_s;
    if (abandoned && !v.abandoned) {
      v.abandoned = true;
      log_->warn("vehicle {}: no velocity command for {:.1f} s: landing", v.id, now_s - *v.command_rx_s);
    }
    if (!abandoned) v.abandoned = false;
    if (abandoned || (fresh && (mode == msg::MODE_LANDING || mode == msg::MODE_LANDED))) {
      cmd = core::Vec3(0, 0, -options_.land_speed_mps);
      if (v.model->position_m().z() <= 0.0) {
        core::Vec3 p = v.model->position_m();
        p.z() = 0.0;
        v.model->reset(p, core::Vec3::Zero());
        v.landed = true;
        log_->info("vehicle {} landed", v.id);
        status_.event(static_cast<double>(wall_now_ns()) * 1e-9, "vehicle " + std::to_string(v.id) + " landed");
        continue;
      }
    } else if (fresh) {
      cmd = dds::to_vec(v.last_command.velocity_enu_mps());
    }
    if (!fresh && v.command_rx_s && v.last_mode != msg::MODE_WAITING) {
      log_->warn("vehicle {}: no velocity command for {:.2f} s: hovering", v.id, now_s - *v.command_rx_s);
    }
    if (abandoned) {
      v.model->set_velocity_command(cmd, now_s - t0_s_);
      v.model->advance(now_s - t0_s_, dt_s);
      continue;
    }
    v.last_mode = mode;
    v.model->set_velocity_command(cmd, now_s - t0_s_);
    v.model->advance(now_s - t0_s_, dt_s);
  }
}

void SimNode::write_status() {
  std::lock_guard lock(mutex_);
  status_.set("node", std::string("sim"));
  status_.set("vehicles", static_cast<double>(vehicles_.size()));
  status_.set("samples_rejected", static_cast<double>(rejects_.total()));
  status_.set("rejected_not-owner", static_cast<double>(rejects_.count(dds::RejectReason::kNotOwner)));
  status_.set("deadline_misses", static_cast<double>(deadline_misses_));
  status_.set("estops", static_cast<double>(estops_));
  status_.set("pose_cell_changes", static_cast<double>(pose_writers_->cell_changes()));
  status_.set("estop_latency_ms_max", estop_latency_ms_max_);
  app::set_percentiles(status_, "command_transport_us", command_transport_us_);
  app::set_percentiles(status_, "pose_to_command_us", pose_to_command_us_);
  int landed = 0;
  for (const auto& v : vehicles_) {
    landed += v.landed ? 1 : 0;
    status_.set("vehicle_" + std::to_string(v.id) + "_landed", v.landed ? 1.0 : 0.0);
    status_.set("vehicle_" + std::to_string(v.id) + "_motors_off", v.motors_off ? 1.0 : 0.0);
    status_.set("vehicle_" + std::to_string(v.id) + "_commands", static_cast<double>(v.commands));
    status_.set("vehicle_" + std::to_string(v.id) + "_emergency_ignored", static_cast<double>(v.emergency_ignored));
  }
  status_.set("landed", landed);
  dds::report_peers(*participant_, status_);
  status_.write();
}

int SimNode::run(app::StopSignal& stop) {
  const double pose_period = 1.0 / pose_rate_hz();
  // Physics runs at a finer period than the poses so that a command is applied within a few ms of
  // its arrival, as on a real airframe, rather than at the next pose tick.
  const double physics_period = pose_period / std::max(1.0, std::ceil(pose_period / options_.physics_period_s));
  t0_s_ = mono_now_s();
  double next = t0_s_ + physics_period;
  double next_pose = t0_s_ + pose_period;
  double last = t0_s_;
  double next_status = t0_s_;
  while (!stop.stopped()) {
    const double wait = next - mono_now_s();
    if (wait > 0 && stop.wait_for(std::chrono::duration<double>(wait))) break;
    const double now = mono_now_s();
    next += physics_period;
    if (next < now) next = now + physics_period;  // overran: skip instead of bursting
    if (now < next_pose - 1e-4) {
      std::lock_guard lock(mutex_);
      step(now, now - last);
      last = now;
      continue;
    }
    next_pose += pose_period;
    if (next_pose < now) next_pose = now + pose_period;
    std::vector<msg::MocapPose> poses;
    std::vector<msg::VehicleStatus> statuses;
    {
      std::lock_guard lock(mutex_);
      step(now, now - last);
      const std::int64_t stamp = wall_now_ns();
      for (auto& v : vehicles_) {
        if (auto it = options_.drop_pose_after_start_s.find(v.id);
            it != options_.drop_pose_after_start_s.end() && start_s_ && now - *start_s_ >= it->second) {
          if (!v.pose_dropped) {
            v.pose_dropped = true;
            log_->warn("fault injection: pose stream of vehicle {} stopped", v.id);
            status_.event(static_cast<double>(stamp) * 1e-9, "pose of vehicle " + std::to_string(v.id) + " dropped");
            status_.set("pose_dropped_t_s", static_cast<double>(stamp) * 1e-9);
          }
          continue;
        }
        msg::MocapPose p;
        p.id(static_cast<std::uint32_t>(v.id));
        p.stamp_ns(stamp);
        p.position_enu_m(dds::to_msg(v.model->position_m()));
        msg::Quaternion q;
        q.w(1.0);
        p.orientation(q);
        p.tracking_valid(true);
        p.velocity_enu_mps(dds::to_msg(v.model->velocity_mps()));
        p.velocity_valid(true);
        poses.push_back(p);
      }
      if (now >= next_status) {
        for (auto& v : vehicles_) {
          msg::VehicleStatus s;
          s.id(static_cast<std::uint32_t>(v.id));
          s.stamp_ns(stamp);
          s.battery_pct(100.0);
          s.link_ok(true);
          s.flying(!v.landed);
          s.bridge_state(v.motors_off ? "motors-off" : v.landed ? "landed" : "flying");
          s.commands_received(static_cast<std::uint32_t>(v.commands));
          statuses.push_back(s);
        }
      }
    }
    last = now;
    for (auto& p : poses) {
      p.stamp_ns(wall_now_ns());  // each sample is stamped as it is published
      if (!pose_writers_->write(p) && !pose_writers_->last_error().empty() && !pose_error_logged_) {
        pose_error_logged_ = true;
        log_->error("pose of vehicle {}: {}", p.id(), pose_writers_->last_error());
      }
    }
    if (!statuses.empty()) {
      for (auto& s : statuses) status_writer_.write(s);
      write_status();
      next_status = now + 0.5;
    }
  }
  write_status();
  log_->info("stopped");
  return 0;
}

}  // namespace flock::simnode
