#include "flock/swarm/monitor.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/dds/convert.hpp"

#include <flock/core/lost_vehicles.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace flock::swarm {

Monitor::Monitor(const config::Preset& preset, common::RunInfo info)
    : preset_(preset),
      recorder_(std::move(info)),
      log_(app::make_logger("monitor")),
      rejects_(std::make_unique<dds::RejectLog>(log_)) {}

Monitor::~Monitor() { dds::close_and_reset(participant_); }

void Monitor::leave_domain() {
  if (participant_) participant_->close();
}

std::expected<std::unique_ptr<Monitor>, dds::DdsError> Monitor::create(const dds::ParticipantOptions& dds,
                                                                       const config::Preset& preset,
                                                                       common::RunInfo info) {
  std::unique_ptr<Monitor> self(new Monitor(preset, std::move(info)));
  auto participant = dds::Participant::create(dds);
  if (!participant) return std::unexpected(participant.error());
  self->participant_ = std::move(*participant);
  Monitor* raw = self.get();
  const double deadline_s = 3.0 * preset.mrf.period_s;

  dds::ReaderCallbacks<msg::UavState> state_cb;
  state_cb.on_sample = [raw](const msg::UavState& s, const eprosima::fastdds::dds::SampleInfo& info) {
    if (auto bad = dds::validate(s, raw->limits_)) {
      raw->rejects_->reject("state", s.id(), *bad);
      return;
    }
    const double now = app::mono_now_s();
    std::lock_guard lock(raw->mutex_);
    auto it = raw->seen_.find(s.id());
    if (it != raw->seen_.end() && it->second.writer != info.publication_handle &&
        !dds::same_process(it->second.writer, info.publication_handle) &&
        now - it->second.rx_s <= raw->preset_.failsafe.neighbour_timeout_s) {
      raw->rejects_->reject("state", s.id(), {dds::RejectReason::kDuplicateId, "two writers publish this id"});
      return;
    }
    raw->seen_[s.id()] = Seen{s, now, info.publication_handle};
  };
  state_cb.on_rejected = [raw](std::uint32_t id, const dds::Rejection& r) { raw->rejects_->reject("state", id, r); };
  state_cb.on_deadline_missed = [raw](const auto& s) {
    std::lock_guard lock(raw->mutex_);
    raw->own_deadline_misses_ += s.total_count_change;
  };
  if (auto r = self->participant_->make_reader<msg::UavState>(state_cb, dds::with_deadline(deadline_s)); !r) {
    return std::unexpected(r.error());
  }
  dds::ReaderCallbacks<msg::MocapPose> pose_cb;
  pose_cb.on_sample = [raw](const msg::MocapPose& p, const auto&) {
    if (dds::validate(p, raw->limits_) || !p.tracking_valid()) return;  // the vehicle's agent counts it
    const core::Vec3 v = p.velocity_valid() ? dds::to_vec(p.velocity_enu_mps()) : core::Vec3::Zero();
    std::lock_guard lock(raw->mutex_);
    raw->posed_[p.id()] = Posed{dds::to_vec(p.position_enu_m()), v, app::mono_now_s()};
  };
  if (auto r = self->participant_->make_reader<msg::MocapPose>(pose_cb); !r) return std::unexpected(r.error());
  dds::ReaderCallbacks<msg::VelocityCommand> cmd_cb;
  cmd_cb.on_sample = [raw](const msg::VelocityCommand& c, const auto&) {
    if (c.pose_stamp_ns() <= 0 || c.stamp_ns() < c.pose_stamp_ns()) return;
    const double us = static_cast<double>(c.stamp_ns() - c.pose_stamp_ns()) * 1e-3;
    std::lock_guard lock(raw->mutex_);
    raw->latency_us_.add(us);
  };
  cmd_cb.on_rejected = [raw](std::uint32_t id, const dds::Rejection& r) {
    raw->rejects_->reject("velocity_command", id, r);
  };
  if (auto r = self->participant_->make_reader<msg::VelocityCommand>(cmd_cb, dds::with_deadline(deadline_s)); !r) {
    return std::unexpected(r.error());
  }
  auto mw = self->participant_->make_writer<msg::MissionCommand>();
  if (!mw) return std::unexpected(mw.error());
  self->mission_writer_ = *mw;
  auto xw = self->participant_->make_writer<msg::SwarmMetrics>();
  if (!xw) return std::unexpected(xw.error());
  self->metrics_writer_ = *xw;
  return self;
}

bool Monitor::send_mission(failsafe::Mission mission, std::uint32_t target_id) {
  msg::MissionCommand m;
  m.target_id(target_id);
  m.kind(dds::to_msg(mission));
  m.stamp_ns(app::wall_now_ns());
  m.seq(++mission_seq_);
  log_->info("mission {} to {}", failsafe::to_string(mission), target_id == 0 ? std::string("all") : std::to_string(target_id));
  if (mission_writer_.write_waiting(m)) return true;
  log_->error("mission {} could not be written within 2 s",
              failsafe::to_string(mission));
  return false;
}

int Monitor::vehicles_alive(double now_s) const {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (const auto& [id, s] : seen_) n += now_s - s.rx_s <= 1.0 ? 1 : 0;
  return n;
}

std::string Monitor::why_missing(std::uint32_t id, const std::string& participant_name, double now_s) const {
  {
    std::lock_guard lock(mutex_);
    if (auto it = seen_.find(id); it != seen_.end() && now_s - it->second.rx_s <= 1.0) return {};
  }
  std::optional<dds::PeerView> peer;
  for (const auto& p : participant_->peers())
    if (p.id.name == participant_name) peer = p;
  if (!peer) return "its participant '" + participant_name + "' was never discovered by the monitor";
  if (peer->state == dds::PeerState::kPending)
    return fmt::format("discovered ({}) but not authenticated with the monitor for {:.0f} s", peer->id.guid,
                       peer->since_s);
  if (peer->state == dds::PeerState::kRefused)
    return fmt::format("refused by the monitor's access control ({}, {})", peer->id.guid,
                       peer->id.subject.empty() ? "no subject" : peer->id.subject);
  std::lock_guard lock(mutex_);
  if (auto it = posed_.find(id); it == posed_.end() || now_s - it->second.rx_s > 1.0)
    return "its participant is " + std::string(dds::to_string(peer->state)) + ", but no pose of vehicle " +
           std::to_string(id) + " is heard (the pose source)";
  return "its participant is " + std::string(dds::to_string(peer->state)) + " and its pose is heard, but no state "
         "of it (see its log and status file)";
}

void Monitor::sample(double t_s, double now_s) {
  std::vector<common::RecordedVehicle> frame;
  {
    const double current_s = 6.0 * preset_.mrf.period_s;  // two deadlines late: not current
    std::lock_guard lock(mutex_);
    for (const auto& [id, s] : seen_) {
      if (now_s - s.rx_s > current_s) continue;
      common::RecordedVehicle v;
      v.state = dds::to_core(s.state, false);
      v.mode = std::string(failsafe::to_string(dds::from_msg(s.state.mode())));
      for (auto n : s.state.neighbour_ids()) v.neighbour_ids.push_back(static_cast<int>(n));
      frame.push_back(std::move(v));
    }
    for (const auto& [id, p] : posed_) {
      if (now_s - p.rx_s > current_s || p.position_m.z() <= core::kLandedAltitude_m) continue;
      const auto s = seen_.find(id);
      if (s != seen_.end() && now_s - s->second.rx_s <= current_s) continue;  // recorded from its state
      common::RecordedVehicle v;
      v.state.id = static_cast<int>(id);
      v.state.role = s != seen_.end() && s->second.state.role() == msg::ROLE_LEADER ? core::Role::kLeader
                                                                                     : core::Role::kFollower;
      v.state.position_m = p.position_m;
      v.state.velocity_mps = p.velocity_mps;
      v.mode = "LOST";
      frame.push_back(std::move(v));
    }
  }
  if (frame.size() < 2) return;  // no pair to measure
  recorder_.record(t_s, frame);
  const auto& m = recorder_.last_metrics();
  msg::SwarmMetrics out;
  out.stamp_ns(app::wall_now_ns());
  out.t_s(t_s);
  out.vehicles(static_cast<std::uint32_t>(frame.size()));
  out.order(m.order);
  out.d_min_m(m.d_min_m);
  out.d_avg_m(m.d_avg_m);
  out.d_max_m(m.d_max_m);
  double effort = 0;
  int followers = 0;
  for (const auto& v : frame) {
    if (v.state.role == core::Role::kLeader || v.mode == "LOST") continue;
    effort += v.state.last_input_mps2.norm();
    ++followers;
  }
  out.effort_mps2(followers ? effort / followers : 0.0);
  out.unsafe_count(m.unsafe ? 1 : 0);
  metrics_writer_.write(out);
}

Progress Monitor::progress(double now_s) const {
  Progress p;
  {
    std::lock_guard lock(mutex_);
    for (const auto& [id, s] : seen_) {
      if (now_s - s.rx_s > 1.0) {
        ++p.modes["LOST"];
        continue;
      }
      ++p.modes[std::string(failsafe::to_string(dds::from_msg(s.state.mode())))];
      ++p.vehicles;
    }
  }
  if (recorder_.steps() > 0) {
    p.have_metrics = true;
    p.order = recorder_.last_metrics().order;
    p.d_min_m = recorder_.last_metrics().d_min_m;
  }
  return p;
}

std::map<std::string, double> Monitor::extras() const {
  std::lock_guard lock(mutex_);
  double misses = static_cast<double>(own_deadline_misses_);
  double rejected = static_cast<double>(rejects_->total());
  for (const auto& [id, s] : seen_) {
    misses += s.state.deadline_misses();
    rejected += s.state.samples_rejected();
  }
  return {{"deadline_misses", misses},
          {"samples_rejected", rejected},
          {"latency_us_p50", latency_us_.percentile(0.50)},
          {"latency_us_p99", latency_us_.percentile(0.99)},
          {"latency_us_p999", latency_us_.percentile(0.999)},
          {"latency_samples", static_cast<double>(latency_us_.count())}};
}

}  // namespace flock::swarm
