#include "flock/agent/vehicle_node.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/dds/convert.hpp"

#include <flock/core/jog.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace flock::agent {

using app::mono_now_s;
namespace fdds = eprosima::fastdds::dds;

namespace {
double wall_s() { return static_cast<double>(app::wall_now_ns()) * 1e-9; }
/// A second writer of our own id silences our velocity commands until it has been quiet this long.
constexpr double kDuplicateHoldoffS = 1.0;
/// With spatial partitions: an own pose source not in them this long after the first own pose
/// is taken for a source that never will be (warned once).
constexpr double kForeignPoseSourceS = 2.0;
/// A figure of the status file that was not measured: null in its JSON.
constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();
}  // namespace

VehicleNode::VehicleNode(const config::Preset& preset, VehicleOptions options, std::unique_ptr<core::Guidance> guidance)
    : preset_(preset),
      options_(std::move(options)),
      guidance_(std::move(guidance)),
      role_(guidance_->role()),
      log_(app::make_logger(std::string(node_name(role_)) + "." + std::to_string(options_.id))),
      rejects_(log_),
      status_(options_.status_file),
      machine_(preset.failsafe, role_ == core::Role::kFollower),
      state_loss_(preset.failsafe.link_window_s),
      dt_s_(preset.mrf.period_s),
      obstacle_range_m_(preset.mrf.desired_distance_m()),
      sensing_radius_m_(preset.mrf.sensing_radius_m) {}

VehicleNode::~VehicleNode() { dds::close_and_reset(participant_); }

std::expected<std::unique_ptr<VehicleNode>, dds::DdsError> VehicleNode::create(const dds::ParticipantOptions& dds,
                                                                           const config::Preset& preset,
                                                                           const VehicleOptions& options,
                                                                           std::unique_ptr<core::Guidance> guidance) {
  if (options.id < 1 || options.id > 254) {
    return std::unexpected(dds::DdsError{dds::DdsErrc::kBadOption, "--id " + std::to_string(options.id) + " is outside 1..254"});
  }
  if (!guidance) return std::unexpected(dds::DdsError{dds::DdsErrc::kBadOption, "no guidance"});
  std::unique_ptr<VehicleNode> self(new VehicleNode(preset, options, std::move(guidance)));
  if (auto c = self->connect(dds); !c) return std::unexpected(c.error());
  if (auto d = self->check_duplicate_id(); !d) return std::unexpected(d.error());
  return self;
}

std::expected<void, dds::DdsError> VehicleNode::connect(const dds::ParticipantOptions& dds) {
  dds::ParticipantOptions own = dds;
  own.vehicle_id = static_cast<std::uint32_t>(options_.id);  // with security: the enclave must be this vehicle's
  auto participant = dds::Participant::create(own);
  if (!participant) return std::unexpected(participant.error());
  participant_ = std::move(*participant);
  const double deadline_s = 3.0 * dt_s_;
  const dds::Naming naming = participant_->options().naming();
  spatial_ = dds::spatial_partitions_on(preset_.cells, naming);
  log_->debug("{}", dds::describe_spatial(preset_.cells, naming));
  if (spatial_) {
    // The swarm's partition until the first own pose says which cell this vehicle is in, and
    // until the own pose's writer is known to publish in this vehicle's pose partition.
    auto sub = participant_->make_subscriber({dds::dds_partition(naming)});
    if (!sub) return std::unexpected(sub.error());
    neighbour_subscriber_ = *sub;
    auto own = participant_->make_subscriber(
        {dds::pose_partition(naming, static_cast<std::uint32_t>(options_.id)), dds::dds_partition(naming)});
    if (!own) return std::unexpected(own.error());
    own_pose_subscriber_ = *own;
  }

  dds::ReaderCallbacks<msg::UavState> state_cb;
  state_cb.on_sample = [this](const msg::UavState& s, const fdds::SampleInfo& i) { on_state(s, i); };
  state_cb.on_liveliness_changed = [this](const auto& s) { on_state_liveliness(s); };
  state_cb.on_deadline_missed = [this](const auto& s) {
    {
      std::lock_guard lock(mutex_);
      if (spatial_ && !state_instance_id_.contains(s.last_instance_handle)) return;  // a forgotten vehicle's
    }
    on_deadline_missed("state", s.total_count_change);
  };
  state_cb.on_rejected = [this](std::uint32_t id, const dds::Rejection& r) { rejects_.reject("state", id, r); };
  state_cb.on_matched = [this](const auto& s) {
    if (s.current_count_change < 0) on_writer_unmatched(true, s.last_publication_handle);
  };
  if (auto r = participant_->make_reader<msg::UavState>(state_cb, dds::with_deadline(deadline_s), neighbour_subscriber_);
      !r) {
    return std::unexpected(r.error());
  }
  dds::ReaderCallbacks<msg::MocapPose> pose_cb;
  pose_cb.on_sample = [this](const msg::MocapPose& p, const auto& info) { on_pose(p, info, true); };
  pose_cb.on_deadline_missed = [this](const auto& s) { on_pose_deadline_missed(s); };
  pose_cb.on_matched = [this](const auto& s) {
    if (s.current_count_change < 0) on_writer_unmatched(false, s.last_publication_handle);
  };
  // No DDS content filter ("id = N") on purpose: Fast DDS 2.9's SQL filter crashed the pose writers
  // (flock-mocap-bridge under ASan in DDSFilterExpression::evaluate; flock-sim once in release
  // while a filtered reader's participant was being removed; cf. eProsima/Fast-DDS#4878). With
  // spatial partitions the own pose has a partition of its own instead; a pose of another id that
  // arrives here anyway (the swarm's partition, or no spatial partitions) is an airframe's.
  if (auto r = participant_->make_reader<msg::MocapPose>(pose_cb, dds::with_deadline(deadline_s), own_pose_subscriber_);
      !r) {
    return std::unexpected(r.error());
  }
  if (spatial_) {
    // The airframes of the block: the decimated copies in the cells, on "airframe_pose" (a topic of
    // their own: dds::AirframePose says why). No deadline requested: a vehicle's own agent watches
    // its pose; a copy's writer offers one of its own.
    dds::ReaderCallbacks<dds::AirframePose> airframe_cb;
    airframe_cb.on_sample = [this](const msg::MocapPose& p, const auto& info) { on_pose(p, info, false); };
    airframe_cb.on_matched = [this](const auto& s) {
      if (s.current_count_change < 0) on_writer_unmatched(false, s.last_publication_handle);
    };
    if (auto r = participant_->make_reader<dds::AirframePose>(airframe_cb, {}, neighbour_subscriber_); !r)
      return std::unexpected(r.error());
  }
  dds::ReaderCallbacks<msg::MissionCommand> mission_cb;
  mission_cb.on_sample = [this](const msg::MissionCommand& m, const auto& i) { on_mission(m, i); };
  if (auto r = participant_->make_reader<msg::MissionCommand>(mission_cb); !r) return std::unexpected(r.error());

  // The leader's state also goes to "<swarm>.leader", which every vehicle reads wherever it is.
  std::vector<std::string> fixed;
  if (spatial_ && role_ == core::Role::kLeader) fixed.push_back(dds::leader_partition(naming));
  auto sw = dds::CellWriter<msg::UavState>::create(*participant_, preset_.cells, dds::with_deadline(deadline_s), fixed);
  if (!sw) return std::unexpected(sw.error());
  state_writer_.emplace(std::move(*sw));
  auto cw = participant_->make_writer<msg::VelocityCommand>(dds::with_deadline(deadline_s));
  if (!cw) return std::unexpected(cw.error());
  command_writer_ = *cw;
  return {};
}

std::expected<void, dds::DdsError> VehicleNode::check_duplicate_id() {
  if (options_.id_check_s <= 0) return {};
  std::this_thread::sleep_for(std::chrono::duration<double>(options_.id_check_s));
  std::lock_guard lock(mutex_);
  if (duplicate_seen_) {
    return std::unexpected(dds::DdsError{
        dds::DdsErrc::kDuplicateId,
        "another process already publishes the state of vehicle " + std::to_string(options_.id) +
            " on this domain and swarm; refusing to run a second one (stop it, or pick another --id)"});
  }
  return {};
}

void VehicleNode::on_deadline_missed(const char* topic, std::uint32_t count) {
  std::lock_guard lock(mutex_);
  deadline_misses_ += count;
  if (warn_limit_.allow(std::string("deadline.") + topic)) {
    log_->warn("{} deadline ({:.0f} ms) missed ({} so far)", topic, 3e3 * dt_s_, deadline_misses_);
  }
}

void VehicleNode::on_pose_deadline_missed(const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) {
  {
    std::lock_guard lock(mutex_);
    if (own_pose_instance_ && s.last_instance_handle != *own_pose_instance_) return;  // another id's pose
  }
  on_deadline_missed("pose", s.total_count_change);
}

void VehicleNode::on_writer_unmatched(bool state, const eprosima::fastrtps::rtps::InstanceHandle_t& writer) {
  std::lock_guard lock(mutex_);
  if (!spatial_ || !pose_) return;  // before the first own pose every vehicle is read: a writer gone is gone
  const core::Vec3 self = dds::to_vec(pose_->position_enu_m());
  const double radius_m = preset_.cells.guaranteed_radius_m();
  const auto beyond = [&](const core::Vec3& p) { return std::hypot(p.x() - self.x(), p.y() - self.y()) > radius_m; };
  if (state) {
    for (auto it = others_.begin(); it != others_.end();) {
      const core::Vec3 at = dds::to_vec(it->second.state.position_enu_m());
      if (it->second.writer != writer || !beyond(at)) {
        ++it;
        continue;
      }
      const std::uint32_t id = it->first;
      log_->debug("vehicle {} left the block ({:.1f} m away): forgotten", id, std::hypot(at.x() - self.x(), at.y() - self.y()));
      state_loss_.forget(id);
      std::erase_if(state_instance_id_, [id](const auto& e) { return e.second == id; });
      it = others_.erase(it);
      ++neighbours_forgotten_;
    }
    return;
  }
  for (auto it = other_pose_writer_.begin(); it != other_pose_writer_.end();) {
    const auto pose = other_pose_m_.find(it->first);
    if (it->second != writer || (pose != other_pose_m_.end() && !beyond(pose->second))) {
      ++it;
      continue;
    }
    if (pose != other_pose_m_.end()) other_pose_m_.erase(pose);
    it = other_pose_writer_.erase(it);
  }
}

void VehicleNode::apply_cell_change() {
  std::optional<core::Cell> target;
  bool whole_swarm = false;
  {
    std::lock_guard lock(mutex_);
    if (!spatial_ || !cell_ || (cell_ == applied_cell_ && read_whole_swarm_ == applied_whole_swarm_)) return;
    target = cell_;
    whole_swarm = read_whole_swarm_;
  }
  // Outside the lock: moving the subscriber may unmatch writers, whose callbacks take it.
  const dds::Naming naming = participant_->options().naming();
  auto partitions = dds::block_partitions(naming, *target);
  if (whole_swarm) partitions.push_back(dds::dds_partition(naming));
  auto sub = neighbour_subscriber_->set_partitions(partitions);
  if (sub) {
    std::vector<std::string> own{dds::pose_partition(naming, static_cast<std::uint32_t>(options_.id))};
    if (whole_swarm) own.push_back(dds::dds_partition(naming));
    sub = own_pose_subscriber_->set_partitions(own);
  }
  auto pub = sub ? state_writer_->set_cell(*target) : std::expected<bool, dds::DdsError>(std::unexpected(sub.error()));
  std::lock_guard lock(mutex_);
  cell_move_failed_ = !pub;
  if (!pub) {
    if (warn_limit_.allow("cell")) log_->warn("cannot move to cell ({}, {}): {}", target->ix, target->iy, pub.error().message);
    return;
  }
  if (applied_cell_ && applied_cell_ != target) {
    ++cell_changes_;
    log_->debug("cell ({}, {}) -> ({}, {}): reading {}", applied_cell_->ix, applied_cell_->iy, target->ix, target->iy,
                dds::cell_partition(naming, *target));
  } else if (!applied_cell_) {
    log_->debug("first cell ({}, {}): reading its 3 x 3 block and the leader{}", target->ix, target->iy,
                whole_swarm ? ", and the swarm partition until the own pose's source is known to publish in its pose partition" : "");
  }
  if (applied_whole_swarm_ && !whole_swarm)
    log_->debug("the own pose's source publishes in the spatial partitions: reading only the block and the own pose's");
  applied_cell_ = target;
  applied_whole_swarm_ = whole_swarm;
}

void VehicleNode::on_pose(const msg::MocapPose& p, const eprosima::fastdds::dds::SampleInfo& info, bool own_reader) {
  {
    std::lock_guard lock(mutex_);
    ++pose_rx_;
    pose_rx_bytes_ += msg::MocapPose::getCdrSerializedSize(p) + 4;  // + the CDR encapsulation header
  }
  if (p.id() != static_cast<std::uint32_t>(options_.id)) {
    // Another vehicle's pose: kept only as where its airframe is, should its state stop. A bad
    // one is dropped here and counted by that vehicle's own agent.
    if (dds::validate(p, limits_) || !p.tracking_valid()) return;
    std::lock_guard lock(mutex_);
    other_pose_m_[p.id()] = dds::to_vec(p.position_enu_m());
    other_pose_writer_[p.id()] = info.publication_handle;
    return;
  }
  if (!own_reader) return;  // the own airframe's copy in the cells: the own pose comes at its full rate
  const std::optional<bool> source_in_pose_partitions =
      spatial_ ? participant_->writer_in_pose_partitions(info.publication_handle) : std::optional<bool>();
  {
    std::lock_guard lock(mutex_);
    ++own_pose_rx_;
    own_pose_instance_ = info.instance_handle;
    if (source_in_pose_partitions) own_pose_in_partition_ = source_in_pose_partitions;
    // A pose writer seen "not in the pose partitions" is a foreign source only once it lasts (an
    // agent's first poses may come from the swarm's partition before discovery has told it all;
    // warned once, then kept quiet).
    const double now_s = mono_now_s();
    if (!first_own_pose_s_) first_own_pose_s_ = now_s;
    if (own_pose_in_partition_ == std::optional<bool>(false) && !foreign_pose_source_ &&
        now_s - *first_own_pose_s_ > kForeignPoseSourceS) {
      foreign_pose_source_ = true;
      log_->warn("the own pose comes from a writer that does not publish in its pose partition '{}' (a pose source "
                 "other than flock-sim and flock-mocap-bridge?): reading the whole swarm partition '{}' as well, "
                 "so traffic per agent is O(N) (docs/swarm.md, \"Spatial partitions\")",
                 dds::pose_partition(participant_->options().naming(), static_cast<std::uint32_t>(options_.id)),
                 dds::dds_partition(participant_->options().naming()));
    }
    read_whole_swarm_ = own_pose_in_partition_ != std::optional<bool>(true);
  }
  if (auto bad = dds::validate(p, limits_)) {
    rejects_.reject("pose", p.id(), *bad);
    return;
  }
  if (!p.tracking_valid()) {
    if (warn_limit_.allow("tracking")) log_->warn("pose sample with tracking_valid = false ignored");
    return;
  }
  std::optional<Outgoing> out;
  bool stepped = false;
  bool cell_changed = false;
  {
    std::lock_guard lock(mutex_);
    const core::Vec3 pos = dds::to_vec(p.position_enu_m());
    if (spatial_) {
      if (auto next = core::next_cell(cell_, pos.x(), pos.y(), preset_.cells); next && next != cell_) {
        cell_ = next;
        cell_move_failed_ = false;  // a new cell: try again
      }
      cell_changed = cell_ != applied_cell_;
    }
    const double stamp_s = static_cast<double>(p.stamp_ns()) * 1e-9;
    if (p.velocity_valid()) {
      velocity_est_mps_ = dds::to_vec(p.velocity_enu_mps());
      velocity_filter_.reset();
    } else if (velocity_filter_.update(stamp_s, pos)) {
      velocity_est_mps_ = velocity_filter_.velocity_mps();
    }
    pose_ = p;
    const double rx_s = mono_now_s();
    if (pose_rx_s_ > 0.0) pose_interval_s_ += 0.1 * (std::min(rx_s - pose_rx_s_, 2.0 * dt_s_) - pose_interval_s_);
    pose_rx_s_ = rx_s;
    recoveries_at_pose_ = participant_->recoveries();
    pose_rx_wall_s_ = wall_s();
    rx_delay_us_.add((pose_rx_wall_s_ - stamp_s) * 1e6);
    ++pose_seq_;
    // A pose due for a step is stepped here, in the receiving thread: no wake-up of the loop
    // between the pose and its command. An early one is left to the loop (see due_locked).
    if (running_ && pose_rx_s_ - last_step_s_ >= 0.8 * dt_s_) {
      out = cycle_locked(pose_rx_s_, true);
      stepped = true;
    }
  }
  if (stepped) publish(std::move(out));
  if (!stepped || cell_changed) {
    if (auto* w = wake_.load()) w->notify();  // the loop steps, or moves this vehicle's partitions
  }
}

std::optional<VehicleNode::Outgoing> VehicleNode::cycle_locked(double now_s, bool pose_triggered) {
  if (pose_triggered) wake_delay_us_.add((mono_now_s() - pose_rx_s_) * 1e6);
  const double t0 = mono_now_s();
  auto out = step_locked(now_s, pose_triggered);
  step_us_.add((mono_now_s() - t0) * 1e6);
  stepped_pose_seq_ = pose_seq_;
  last_step_s_ = now_s;
  return out;
}

void VehicleNode::on_state(const msg::UavState& s, const fdds::SampleInfo& info) {
  {
    std::lock_guard lock(mutex_);
    ++state_rx_;
    state_rx_bytes_ += msg::UavState::getCdrSerializedSize(s) + 4;  // + the CDR encapsulation header
  }
  if (auto bad = dds::validate(s, limits_)) {
    rejects_.reject("state", s.id(), *bad);
    return;
  }
  const double now = mono_now_s();
  std::lock_guard lock(mutex_);
  if (s.id() == static_cast<std::uint32_t>(options_.id)) {
    if (state_writer_ && info.publication_handle == state_writer_->writer().handle()) return;
    const bool silent_before = !commanding_locked(now);
    duplicate_rx_s_ = now;
    if (!duplicate_seen_) duplicate_seen_ = s.id();
    if (running_ && !silent_before) {
      log_->error("another writer ({}) publishes the state of vehicle {}: two processes command this vehicle; "
                  "this one stops commanding it until the other has been quiet for {:.1f} s (its bridge hovers, "
                  "then lands)", dds::to_string(dds::writer_guid(info)), options_.id, kDuplicateHoldoffS);
      status_.event(wall_s(), "duplicate id at run time: stopped commanding");
    }
    rejects_.reject("state", s.id(), {dds::RejectReason::kDuplicateId, "another writer publishes our own id"});
    return;
  }
  auto it = others_.find(s.id());
  if (it != others_.end()) {
    Other& o = it->second;
    // A new writer of the same process is that process's re-created participant (Participant::recreate).
    if (o.alive && o.writer != info.publication_handle && !dds::same_process(o.writer, info.publication_handle) &&
        now - o.rx_s <= preset_.failsafe.neighbour_timeout_s) {
      rejects_.reject("state", s.id(),
                      {dds::RejectReason::kDuplicateId, "two writers publish this id; keeping the first"});
      return;
    }
    if (o.dropped) log_->info("vehicle {} back", s.id());
    o.state = s;
    o.rx_s = now;
    o.writer = info.publication_handle;
    o.alive = true;
    o.dropped = false;
  } else {
    others_.emplace(s.id(), Other{s, now, info.publication_handle, true, false});
    log_->debug("vehicle {} seen", s.id());
  }
  state_instance_id_[info.instance_handle] = s.id();
  state_loss_.on_sample(s.id(), s.control_seq(), now);
  if (s.role() == msg::ROLE_LEADER) leader_rx_s_ = now;
}

void VehicleNode::on_state_liveliness(const fdds::LivelinessChangedStatus& s) {
  if (s.not_alive_count_change <= 0) return;
  std::lock_guard lock(mutex_);
  for (auto& [id, o] : others_) {
    if (o.alive && o.writer == s.last_publication_handle) {
      o.alive = false;
      log_->warn("vehicle {} lost: its state writer's liveliness lease expired", id);
    }
  }
}

bool VehicleNode::commanding_locked(double now_s) const {
  return !(running_ && duplicate_rx_s_ && now_s - *duplicate_rx_s_ <= kDuplicateHoldoffS);
}

failsafe::Freshness VehicleNode::freshness(double now_s) const {
  failsafe::Freshness f;
  if (pose_) f.pose_age_s = now_s - pose_rx_s_;
  f.state_loss_fraction = state_loss_.loss_fraction(now_s);
  f.dds_reconnecting = participant_->recoveries() > recoveries_at_pose_;
  for (const auto& [id, o] : others_) {
    if (o.state.role() == msg::ROLE_LEADER) {
      // A leader that hovers without its pose, lands or stopped its motors leads nowhere: lost.
      const bool leads = o.alive && !core::leader_counts_as_lost(dds::reported_flight(o.state));
      const double age = leads ? now_s - o.rx_s : 1e9;
      if (!f.leader_age_s || age < *f.leader_age_s) f.leader_age_s = age;
    }
  }
  return f;
}

void VehicleNode::log_transition(const failsafe::Transition& t, double now_s) {
  const double w = wall_s();
  const std::string text = std::string(failsafe::to_string(t.from)) + " -> " + std::string(failsafe::to_string(t.to)) +
                           " (" + std::string(failsafe::to_string(t.reason)) + ")";
  if (t.to == failsafe::Mode::kHold || t.to == failsafe::Mode::kLanding || t.to == failsafe::Mode::kEmergency) {
    log_->warn("mode {}", text);
  } else {
    log_->info("mode {}", text);
  }
  status_.event(w, text);
  if (t.to == failsafe::Mode::kHold && t.reason == failsafe::Reason::kPoseLost) {
    status_.set("pose_lost_last_pose_t_s", pose_rx_wall_s_);
    status_.set("pose_lost_hold_t_s", w);
    log_->warn("own pose lost: last sample {:.0f} ms ago; hovering, landing in {:.2f} s unless it returns",
               (now_s - pose_rx_s_) * 1e3, preset_.failsafe.land_after_s);
  }
  if (t.to == failsafe::Mode::kLanding && t.reason == failsafe::Reason::kPoseLost) status_.set("pose_lost_landing_t_s", w);
  if (t.reason == failsafe::Reason::kLinkDegraded) {
    const double loss = state_loss_.loss_fraction(now_s).value_or(0.0);
    const auto& fs = preset_.failsafe;
    // Once per hold: not again when it comes back after a pose-lost blip inside it.
    if (t.to == failsafe::Mode::kHold && now_s == machine_.link_hold_since_s()) {
      status_.set("link_degraded_hold_t_s", w);
      status_.set("link_degraded_hold_loss_fraction", loss);
      log_->warn("link degraded: {:.0f} % of the other vehicles' state samples lost over the last {:.1f} s (hold "
                 "above {:.0f} %); holding, landing in {:.1f} s unless it recovers to {:.0f} %",
                 loss * 100, fs.link_window_s, fs.link_hold_loss_fraction * 100, fs.link_land_after_s,
                 fs.link_resume_loss_fraction * 100);
    } else if (t.to == failsafe::Mode::kLanding) {
      status_.set("link_degraded_landing_t_s", w);
      log_->warn("link still degraded after {:.1f} s: {:.0f} % of the state samples lost; landing",
                 fs.link_land_after_s, loss * 100);
    }
  }

  // When the hold began: a pose-lost blip inside it (HOLD -> HOLD) does not restart it.
  if (t.to == failsafe::Mode::kHold && t.reason == failsafe::Reason::kLeaderLost && t.from != failsafe::Mode::kHold) {
    status_.set("leader_lost_hold_t_s", w);
  }
}

void VehicleNode::on_mission(const msg::MissionCommand& m, const fdds::SampleInfo& info) {
  if (auto bad = dds::validate(m, limits_)) {
    rejects_.reject("mission_command", m.target_id(), *bad);
    return;
  }
  if (m.target_id() != 0 && m.target_id() != static_cast<std::uint32_t>(options_.id)) return;
  const double now = mono_now_s();
  std::optional<Outgoing> out;
  std::unique_lock lock(mutex_);
  if (!mission_gate_.admit(m, info, *log_)) return;
  const failsafe::Mission mission = dds::from_msg(m.kind());
  log_->info("mission {} ({})", failsafe::to_string(mission), m.target_id() == 0 ? "all" : "this vehicle");
  if (auto t = machine_.on_mission(mission, now, freshness(now))) log_transition(*t, now);
  if (mission == failsafe::Mission::kJog) {
    jog_ = std::make_pair(now + m.jog_duration_s(), dds::to_vec(m.jog_velocity_enu_mps()));
  }
  if (mission == failsafe::Mission::kEmergencyStop) {
    estop_latency_ms_ = static_cast<double>(app::wall_now_ns() - m.stamp_ns()) * 1e-6;
    status_.set("estop_latency_ms", estop_latency_ms_);
    log_->warn("EMERGENCY_STOP received {:.1f} ms after it was sent: zero velocity, motors off", estop_latency_ms_);
    if (pose_) out = outgoing_locked(core::Vec3::Zero(), core::Vec3::Zero(), {}, false);
  }
  lock.unlock();
  publish(std::move(out));
}

std::optional<VehicleNode::Outgoing> VehicleNode::step_locked(double now_s, bool pose_triggered) {
  ++steps_;
  const failsafe::Freshness fresh = freshness(now_s);
  if (fresh.state_loss_fraction) state_loss_max_ = std::max(state_loss_max_, *fresh.state_loss_fraction);
  if (auto t = machine_.update(now_s, fresh)) log_transition(*t, now_s);
  if (!pose_) return std::nullopt;  // nothing known about ourselves yet: stay silent
  if (now_s - pose_rx_s_ > preset_.failsafe.pose_timeout_s) {
    // Pose lost: nothing measures our motion any more, so no velocity is claimed.
    velocity_est_mps_.setZero();
    velocity_filter_.reset();
  }

  const bool planar = preset_.mrf.dimension == 2;
  core::VehicleState self;
  self.id = options_.id;
  self.role = role_;
  self.position_m = dds::to_vec(pose_->position_enu_m());
  self.velocity_mps = velocity_est_mps_;
  self.last_input_mps2 = last_input_mps2_;
  if (planar) {
    self.position_m.z() = 0.0;
    self.velocity_mps.z() = 0.0;
  }

  std::vector<core::VehicleState> others;
  others.reserve(others_.size());
  for (auto& [id, o] : others_) {
    const double age = now_s - o.rx_s;
    if (!o.alive || age > preset_.failsafe.neighbour_timeout_s) {
      // Its state is lost, its airframe is not: a stationary obstacle at its latest pose (or its
      // last state's position) until it is known to be on the ground.
      core::OtherVehicle known;
      known.last_state = dds::to_core(o.state, planar);
      known.state_fresh = false;
      known.last_flight = dds::reported_flight(o.state);
      if (auto p = other_pose_m_.find(id); p != other_pose_m_.end()) known.latest_pose_position_m = p->second;
      const auto obstacle = core::clique_member(known, self.position_m, obstacle_range_m_, planar);
      if (!o.dropped) {
        o.dropped = true;
        o.on_ground = false;
        // Counted while this vehicle flocks on a fresh pose: not when the whole swarm shuts down.
        const core::Vec3 at = known.latest_pose_position_m.value_or(known.last_state.position_m);
        if (machine_.mode() == failsafe::Mode::kFlocking && now_s - pose_rx_s_ <= preset_.failsafe.pose_timeout_s &&
            std::hypot(at.x() - self.position_m.x(), at.y() - self.position_m.y()) <= sensing_radius_m_)
          ++lost_within_sensing_;
        log_->warn("vehicle {} lost ({}): kept in the clique as an obstacle at its {} (within {:.2f} m) until it is "
                   "on the ground", id,
                   o.alive ? "no state for " + std::to_string(static_cast<int>(age * 1e3)) + " ms"
                           : std::string("liveliness lost"),
                   known.latest_pose_position_m ? "pose" : "last state's position", obstacle_range_m_);
      }
      if (core::known_on_ground(known)) {
        if (!o.on_ground) {
          o.on_ground = true;
          log_->info("vehicle {} is on the ground: no longer an obstacle", id);
        }
        continue;
      }
      o.on_ground = false;
      if (!obstacle) continue;  // airborne but beyond the obstacle range: it re-enters when it comes near
      others.push_back(*obstacle);
      continue;
    }
    // Bring the neighbour to the instant of our own pose: on one clock, its state is older by
    // the phase between its step and ours (up to one period).
    const double lag_s = std::clamp(app::stamp_difference_s(pose_->stamp_ns(), o.state.stamp_ns()), 0.0,
                                    preset_.failsafe.neighbour_timeout_s);
    others.push_back(core::predict_neighbour(dds::to_core(o.state, planar), lag_s, dt_s_));
  }
  // An airframe whose pose is published but whose state was never heard (its process is not up,
  // or, with DDS-Security, the two never authenticated) is an obstacle at its pose, as a lost one.
  for (const auto& [id, unseen] : unseen_airframes_locked()) {
    if (auto obstacle = core::clique_member(unseen, self.position_m, obstacle_range_m_, planar)) others.push_back(*obstacle);
  }

  core::Vec3 v = core::Vec3::Zero();
  core::Vec3 u = core::Vec3::Zero();
  std::vector<int> neighbours;
  const failsafe::Action action = machine_.action();
  std::optional<core::GuidanceOutput> g;
  if (action == failsafe::Action::kFlock) {
    if (!guided_) guidance_->on_resume(self, now_s);
    g = guidance_->step(self, others, passive_airframes_locked(now_s, planar), now_s, dt_s_);
  } else if (action == failsafe::Action::kHoldSeparated) {
    // Hold = hover in place while keeping separation, around the leader made stationary: the
    // fresh one, or its last known state if it is lost (its airframe is still there).
    std::optional<core::VehicleState> last_known_leader;
    for (const auto& [id, o] : others_) {
      if (o.state.role() != msg::ROLE_LEADER) continue;
      last_known_leader = dds::to_core(o.state, planar);
      break;
    }
    g = guidance_->hold(self, others, last_known_leader, now_s, dt_s_);
  }
  if (g) {
    if (g->valid) {
      v = g->velocity_cmd_mps;
      u = g->input_mps2;
    } else if (warn_limit_.allow("invalid")) {
      log_->warn("controller refused non-finite inputs: hovering this step");
    }
    neighbours = g->neighbour_ids;
  }
  const bool guided = g.has_value();
  guided_ = guided;
  if (jog_ && machine_.mode() == failsafe::Mode::kHold && machine_.reason() == failsafe::Reason::kOperator) {
    if (now_s < jog_->first) {
      v = core::jog_velocity(jog_->second, self, others, preset_.mrf.max_speed_mps, preset_.mrf.desired_distance_m());
    } else {
      jog_.reset();
    }
  }
  if (planar) v.z() = 0.0;
  last_input_mps2_ = u;
  return outgoing_locked(v, u, neighbours, pose_triggered);
}

std::vector<core::Vec3> VehicleNode::passive_airframes_locked(double now_s, bool planar) const {
  std::vector<core::Vec3> out;
  for (const auto& [id, o] : others_) {
    core::OtherVehicle known;
    known.last_state = dds::to_core(o.state, planar);
    known.state_fresh = o.alive && now_s - o.rx_s <= preset_.failsafe.neighbour_timeout_s;
    known.last_flight = dds::reported_flight(o.state);
    if (auto p = other_pose_m_.find(id); p != other_pose_m_.end()) known.latest_pose_position_m = p->second;
    // Flocking and holding followers steer clear of the leader themselves; these do not.
    const bool passive = !known.state_fresh || known.last_flight != core::ReportedFlight::kNominal ||
                         o.state.mode() == msg::MODE_WAITING;
    if (!passive || core::known_on_ground(known)) continue;
    core::Vec3 position_m = known.latest_pose_position_m.value_or(known.last_state.position_m);
    if (planar) position_m.z() = 0.0;
    out.push_back(position_m);
  }
  for (const auto& [id, unseen] : unseen_airframes_locked()) {
    if (core::known_on_ground(unseen)) continue;
    core::Vec3 position_m = *unseen.latest_pose_position_m;
    if (planar) position_m.z() = 0.0;
    out.push_back(position_m);
  }
  return out;
}

std::vector<std::pair<std::uint32_t, core::OtherVehicle>> VehicleNode::unseen_airframes_locked() const {
  std::vector<std::pair<std::uint32_t, core::OtherVehicle>> out;
  for (const auto& [id, position_m] : other_pose_m_) {
    if (others_.contains(id)) continue;
    core::OtherVehicle unseen;
    unseen.last_state.id = static_cast<int>(id);
    unseen.last_state.position_m = position_m;
    unseen.latest_pose_position_m = position_m;
    out.emplace_back(id, unseen);
  }
  return out;
}

void VehicleNode::publish(std::optional<Outgoing> out) {
  if (!out) return;
  bool commanding = true;
  {
    std::lock_guard lock(mutex_);
    commanding = commanding_locked(mono_now_s());
  }
  if (commanding) {
    const double t0 = mono_now_s();
    command_writer_.write(out->command);
    const double took_us = (mono_now_s() - t0) * 1e6;
    std::lock_guard lock(mutex_);
    command_write_us_.add(took_us);
  }
  state_writer_->write(out->state);
}

VehicleNode::Outgoing VehicleNode::outgoing_locked(const core::Vec3& v, const core::Vec3& u,
                                               const std::vector<int>& neighbours, bool pose_triggered) {
  const std::int64_t stamp = app::wall_now_ns();
  msg::VelocityCommand c;
  c.id(static_cast<std::uint32_t>(options_.id));
  c.stamp_ns(stamp);
  c.pose_stamp_ns(pose_triggered ? pose_->stamp_ns() : 0);
  c.velocity_enu_mps(dds::to_msg(v));
  c.input_ff_enu_mps2(dds::to_msg(u));
  c.yaw_rate_radps(0.0);
  c.mode(dds::to_msg(machine_.mode()));

  msg::UavState s;
  s.id(static_cast<std::uint32_t>(options_.id));
  s.role(role_ == core::Role::kLeader ? msg::ROLE_LEADER : msg::ROLE_FOLLOWER);
  s.mode(dds::to_msg(machine_.mode()));
  s.reason(dds::to_msg(machine_.reason()));
  s.stamp_ns(pose_->stamp_ns());  // the state is as old as the pose it was computed from
  s.position_enu_m(pose_->position_enu_m());
  s.velocity_enu_mps(dds::to_msg(velocity_est_mps_));
  s.last_input_enu_mps2(dds::to_msg(u));
  s.control_seq(++control_seq_);
  std::vector<std::uint32_t> ids;
  for (int n : neighbours) {
    if (ids.size() < 32) ids.push_back(static_cast<std::uint32_t>(n));
  }
  s.neighbour_ids(ids);
  s.deadline_misses(static_cast<std::uint32_t>(deadline_misses_));
  s.samples_rejected(static_cast<std::uint32_t>(rejects_.total()));
  return Outgoing{c, s};
}

void VehicleNode::write_status() {
  dds::report_peers(*participant_, status_);
  std::lock_guard lock(mutex_);
  status_.set("node", std::string(node_name(role_)));
  status_.set("id", options_.id);
  status_.set("mode", std::string(failsafe::to_string(machine_.mode())));
  status_.set("reason", std::string(failsafe::to_string(machine_.reason())));
  status_.set("steps", static_cast<double>(steps_));
  status_.set("deadline_misses", static_cast<double>(deadline_misses_));
  status_.set("samples_rejected", static_cast<double>(rejects_.total()));
  status_.set("state_loss_fraction", state_loss_.loss_fraction(mono_now_s()).value_or(kNotMeasured));
  status_.set("state_loss_fraction_max", state_loss_max_);
  for (auto r : dds::kRejectReasons) {
    status_.set("rejected_" + std::string(dds::to_string(r)), static_cast<double>(rejects_.count(r)));
  }
  int alive = 0;
  common::Json alive_ids = common::Json::array();
  for (const auto& [id, o] : others_) {
    if (!o.alive || o.dropped) continue;
    ++alive;
    alive_ids.push_back(id);
  }
  status_.set("others_alive", alive);
  status_.set_json("others_alive_ids", std::move(alive_ids));
  // Airframes with a pose but no state ever heard (e.g. a pair whose secure handshake has not
  // completed): obstacles in the clique.
  common::Json unseen_ids = common::Json::array();
  for (const auto& [id, unseen] : unseen_airframes_locked()) unseen_ids.push_back(id);
  unseen_airframes_max_ = std::max(unseen_airframes_max_, unseen_ids.size());
  status_.set_json("unseen_airframe_ids", std::move(unseen_ids));
  status_.set("unseen_airframes_max", static_cast<double>(unseen_airframes_max_));
  status_.set("commanding", commanding_locked(mono_now_s()) ? 1.0 : 0.0);
  status_.set("duplicate_writer_seen", duplicate_seen_ ? 1.0 : 0.0);
  status_.set("spatial_partitions", spatial_ ? 1.0 : 0.0);
  status_.set("reads_whole_swarm", read_whole_swarm_ ? 1.0 : 0.0);
  status_.set("sensing_radius_m", std::isfinite(sensing_radius_m_) ? sensing_radius_m_ : kNotMeasured);
  status_.set("cell_changes", static_cast<double>(cell_changes_));
  status_.set("cell_ix", applied_cell_ ? static_cast<double>(applied_cell_->ix) : kNotMeasured);
  status_.set("cell_iy", applied_cell_ ? static_cast<double>(applied_cell_->iy) : kNotMeasured);
  status_.set("neighbours_forgotten", static_cast<double>(neighbours_forgotten_));
  status_.set("neighbours_lost_within_sensing", static_cast<double>(lost_within_sensing_));
  // Received samples of every id (before the own-id filter) and their bytes (CDR size), as rates
  // over the time since the previous status write (about 1 s), and in all.
  const double now_s = mono_now_s();
  const double span_s = now_s - status_rx_s_;
  if (status_rx_s_ > 0.0 && span_s > 0.2) {
    status_.set("state_rx_per_s", static_cast<double>(state_rx_ - state_rx_at_status_) / span_s);
    status_.set("pose_rx_per_s", static_cast<double>(pose_rx_ - pose_rx_at_status_) / span_s);
    status_.set("own_pose_rx_per_s", static_cast<double>(own_pose_rx_ - own_pose_rx_at_status_) / span_s);
    status_.set("state_rx_bytes_per_s", static_cast<double>(state_rx_bytes_ - state_bytes_at_status_) / span_s);
    status_.set("pose_rx_bytes_per_s", static_cast<double>(pose_rx_bytes_ - pose_bytes_at_status_) / span_s);
  }
  if (status_rx_s_ == 0.0 || span_s > 0.2) {
    status_rx_s_ = now_s;
    state_rx_at_status_ = state_rx_;
    pose_rx_at_status_ = pose_rx_;
    own_pose_rx_at_status_ = own_pose_rx_;
    state_bytes_at_status_ = state_rx_bytes_;
    pose_bytes_at_status_ = pose_rx_bytes_;
  }
  status_.set("state_rx_samples", static_cast<double>(state_rx_));
  status_.set("pose_rx_samples", static_cast<double>(pose_rx_));
  status_.set("state_rx_bytes", static_cast<double>(state_rx_bytes_));
  status_.set("pose_rx_bytes", static_cast<double>(pose_rx_bytes_));
  app::set_percentiles(status_, "pose_rx_delay_us", rx_delay_us_);
  app::set_percentiles(status_, "wake_delay_us", wake_delay_us_);
  app::set_percentiles(status_, "step_us", step_us_);
  app::set_percentiles(status_, "command_write_us", command_write_us_);
  status_.write();
}

int VehicleNode::run(app::StopSignal& stop) {
  wake_ = &stop;
  {
    std::lock_guard lock(mutex_);
    running_ = true;
  }
  const double now0 = mono_now_s();
  if (options_.autostart) {
    std::lock_guard lock(mutex_);
    if (auto t = machine_.on_mission(failsafe::Mission::kStart, now0, freshness(now0))) log_transition(*t, now0);
  }
  log_->info("running: {} every {:.0f} ms", role_ == core::Role::kLeader ? "path" : "controller", dt_s_ * 1e3);
  double next_status = now0;
  {
    std::lock_guard lock(mutex_);
    last_step_s_ = now0;
  }
  // The loop steps what the pose callback did not. An early pose: 0.8 periods after the last step
  // when poses come about once a period (so a late step cannot lock the cycle into stepping every
  // pose late), a full period after it when several come per period (120 Hz mocap: the callback
  // steps the first fresh pose after 0.8 periods; the loop only if none comes). No pose at all
  // (lost): 1.5 periods after the last step, so the failsafes run on time.
  auto due_locked = [this] {
    if (pose_seq_ == stepped_pose_seq_) return last_step_s_ + 1.5 * dt_s_;
    return last_step_s_ + (pose_interval_s_ < 0.5 * dt_s_ ? 1.0 : 0.8) * dt_s_;
  };
  while (!stop.stopped()) {
    std::optional<Outgoing> out;
    bool stepped = false;
    double due_s = 0.0;
    std::uint64_t seen_seq = 0;
    const double now = mono_now_s();
    {
      std::lock_guard lock(mutex_);
      if (now >= due_locked()) {
        out = cycle_locked(now, pose_seq_ != stepped_pose_seq_);
        stepped = true;
      }
      due_s = due_locked();
      seen_seq = pose_seq_;
    }
    if (stepped) publish(std::move(out));
    apply_cell_change();
    if (now >= next_status) {
      write_status();
      next_status = now + 1.0;
    }
    // Woken early by a pose the callback left to the loop: the due time is recomputed.
    const auto another_pose = [this, seen_seq] {
      std::lock_guard lock(mutex_);
      return pose_seq_ != seen_seq ||
             ((cell_ != applied_cell_ || read_whole_swarm_ != applied_whole_swarm_) && !cell_move_failed_);
    };
    const double wake_s = std::min(due_s, next_status);
    if (stop.wait_for(std::chrono::duration<double>(std::max(0.0, wake_s - mono_now_s())), another_pose)) break;
  }
  write_status();
  wake_ = nullptr;
  log_->info("stopped");
  return 0;
}

}  // namespace flock::agent
