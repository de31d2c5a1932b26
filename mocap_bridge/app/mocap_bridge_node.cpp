#include "mocap_bridge_node.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/app/logging.hpp"

#include <algorithm>
#include <cmath>

namespace flock::mocap {

using mocap::BodyVerdict;
using mocap::FrameVerdict;

std::expected<std::unique_ptr<MocapBridgeNode>, std::string> MocapBridgeNode::create(
    const dds::ParticipantOptions& dds_options, MocapBridgeOptions options) {
  if (options.bodies.empty()) return std::unexpected(std::string("no --body RIGID_BODY:VEHICLE mapping given"));
  if (!(options.mocap_rate_hz > 0.0 && options.mocap_rate_hz <= 10000.0)) {
    return std::unexpected("--mocap-rate-hz must be within (0, 10000], got " + std::to_string(options.mocap_rate_hz));
  }
  if (auto ok = mocap::validate(options.tracking); !ok) {
    return std::unexpected("pose tracking: " + ok.error().field + " " + ok.error().message);
  }
  auto client = natnet::NatNetClient::create(options.natnet);
  if (!client) return std::unexpected("NatNet client: " + client.error().message);
  std::unique_ptr<MocapBridgeNode> self(new MocapBridgeNode(std::move(options), std::move(*client)));
  auto participant = dds::Participant::create(dds_options);
  if (!participant) return std::unexpected(participant.error().message);
  self->participant_ = std::move(*participant);
  if (auto ok = self->options_.cells.validate(); !ok) return std::unexpected("dds." + ok.error().message);
  self->pose_writers_.emplace(*self->participant_, self->options_.cells,
                              dds::with_deadline(3.0 / self->options_.mocap_rate_hz));
  self->log_->info("{}", dds::describe_spatial(self->options_.cells, dds_options.naming()));
  const auto& n = self->options_.natnet;
  self->log_->info("NatNet server {} command port {}, {} (data port {}, group {}), {} bodies, {}-up", n.server_ip,
                   n.command_port, n.unicast ? "unicast" : "multicast", n.data_port, n.multicast_group,
                   self->options_.bodies.size(), self->options_.up_axis == natnet::UpAxis::y ? "Y" : "Z");
  const auto& t = self->options_.tracking;
  const auto g = core::steady_state_gains(t.estimator, self->options_.mocap_rate_hz);
  self->log_->info("pose tracking: noise {} m, velocity filter alpha {:.3f} beta {:.4f} at {} Hz, max speed {} m/s, "
                   "jump gate {} m, frozen after {} s, new track after {} s",
                   t.estimator.position_noise_m, g.alpha, g.beta, self->options_.mocap_rate_hz, t.estimator.max_speed_mps,
                   t.jump_gate_m, t.frozen_body_s, t.estimator.reinit_after_s);
  if (t.estimator.manoeuvre_nis_ratio > 0.0) {
    core::VelocityEstimatorParams fast = t.estimator;
    fast.acceleration_psd_m2ps3 = t.estimator.manoeuvre_psd_m2ps3;
    const auto m = core::steady_state_gains(fast, self->options_.mocap_rate_hz);
    self->log_->info("velocity filter: manoeuvres (innovations {}x their long-run level) get alpha {:.3f} beta {:.4f}",
                     t.estimator.manoeuvre_nis_ratio, m.alpha, m.beta);
  } else {
    self->log_->info("velocity filter: manoeuvre detection off (fixed gains)");
  }
  return self;
}

MocapBridgeNode::MocapBridgeNode(MocapBridgeOptions options, natnet::NatNetClient client)
    : options_(std::move(options)),
      client_(std::move(client)),
      log_(app::make_logger("mocap_bridge")),
      tracker_(options_.tracking) {}

std::string_view MocapBridgeNode::to_string(mocap::FrameVerdict v) {
  switch (v) {
    case FrameVerdict::kAccepted: return "accepted";
    case FrameVerdict::kFrameNumberNotAdvancing: return "frame number does not advance";
    case FrameVerdict::kTimeNotAdvancing: return "timestamp does not advance";
  }
  return "?";
}

bool MocapBridgeNode::publish(const natnet::FrameOfData& frame, double now_s) {
  if (const auto v = tracker_.accept_frame(frame.frame_number, frame.timestamp_s, now_s); v != FrameVerdict::kAccepted) {
    ++frames_stale_;
    if (limiter_.allow("stale")) {
      log_->warn("frame {} (t {:.4f} s) dropped: {} ({} so far; frozen or replayed Motive stream?)", frame.frame_number,
                 frame.timestamp_s, to_string(v), frames_stale_);
    }
    return false;
  }
  const auto extraction = natnet::extract_poses(frame, options_.bodies, options_.up_axis);
  untracked_ += extraction.untracked;
  unmapped_ += extraction.unmapped;
  invalid_ += extraction.invalid;
  if (extraction.untracked > 0 && limiter_.allow("untracked")) {
    log_->warn("frame {}: {} mapped rigid bodies not tracked; no pose published for them", frame.frame_number,
               extraction.untracked);
  }
  const double rx_wall_s = static_cast<double>(app::wall_now_ns()) * 1e-9;
  const auto stamp_ns = static_cast<std::int64_t>(std::llround(stamp_wall_s(frame, rx_wall_s) * 1e9));
  for (const auto& pose : extraction.poses) {
    const core::Vec3 p(pose.position_enu_m.x, pose.position_enu_m.y, pose.position_enu_m.z);
    const auto& q = pose.orientation_enu;
    const auto u = tracker_.update_body(pose.vehicle_id, frame.timestamp_s, p, {q.x, q.y, q.z, q.w});
    msg::MocapPose sample;
    sample.id(static_cast<std::uint32_t>(pose.vehicle_id));
    sample.stamp_ns(stamp_ns);
    sample.position_enu_m().x(p.x());
    sample.position_enu_m().y(p.y());
    sample.position_enu_m().z(p.z());
    sample.orientation().x(q.x);
    sample.orientation().y(q.y);
    sample.orientation().z(q.z);
    sample.orientation().w(q.w);
    const bool tracked = u.verdict == BodyVerdict::kTracked;
    sample.tracking_valid(tracked);
    sample.velocity_valid(tracked);
    if (tracked) {
      sample.velocity_enu_mps().x(u.velocity_mps.x());
      sample.velocity_enu_mps().y(u.velocity_mps.y());
      sample.velocity_enu_mps().z(u.velocity_mps.z());
    }
    if (u.verdict == BodyVerdict::kFrozen) {
      ++frozen_;
      if (limiter_.allow("frozen." + std::to_string(pose.vehicle_id))) {
        log_->warn("vehicle {}: frozen pose (identical for {:.2f} s while frames advance): reported untracked",
                   pose.vehicle_id, tracker_.params().frozen_body_s);
      }
    } else if (u.verdict == BodyVerdict::kJump) {
      ++jumps_;
      if (limiter_.allow("jump." + std::to_string(pose.vehicle_id))) {
        log_->warn("vehicle {}: pose jumped {:.3f} m from its track (gate {:.3f} m): reported untracked ({} so far)",
                   pose.vehicle_id, u.jump_m, u.gate_m, jumps_);
      }
    } else if (u.track_restarted) {
      log_->warn("vehicle {}: new track at ({:.3f}, {:.3f}, {:.3f}) m after {:.2f} s without an accepted pose",
                 pose.vehicle_id, p.x(), p.y(), p.z(), tracker_.params().estimator.reinit_after_s);
    }
    if (pose_writers_->write(sample)) {
      ++poses_published_;
    } else if (limiter_.allow("write")) {
      log_->error("pose write failed for vehicle {}{}", pose.vehicle_id,
                  pose_writers_->last_error().empty() ? std::string() : ": " + pose_writers_->last_error());
    }
  }
  return true;
}

double MocapBridgeNode::stamp_wall_s(const natnet::FrameOfData& frame, double rx_wall_s) {
  constexpr double kDriftAllowance = 1e-3;  // s per s: far above any crystal's drift
  constexpr double kResync_s = 0.5;
  const double t = frame.timestamp_s;
  const double offset = rx_wall_s - t;
  const bool increasing = std::isfinite(t) && last_frame_time_s_ && t > *last_frame_time_s_;
  if (!clock_offset_s_ || !increasing || offset < *clock_offset_s_ || offset - *clock_offset_s_ > kResync_s) {
    clock_offset_s_ = offset;
  } else {
    clock_offset_s_ = std::min(offset, *clock_offset_s_ + kDriftAllowance * (rx_wall_s - last_rx_wall_s_));
  }
  last_frame_time_s_ = t;
  last_rx_wall_s_ = rx_wall_s;
  return std::isfinite(t) ? t + *clock_offset_s_ : rx_wall_s;
}

void MocapBridgeNode::report(double now_s) {
  const auto& cs = client_.stats();
  if (cs.foreign_datagrams > foreign_reported_ && limiter_.allow("foreign")) {
    log_->warn("{} datagrams from {} dropped: only {} is trusted (is --server-ip Motive's Local Interface?)",
               cs.foreign_datagrams - foreign_reported_, cs.last_foreign_source.to_string(), options_.natnet.server_ip);
    foreign_reported_ = cs.foreign_datagrams;
  }
  const double silence_s = last_frame_s_ ? now_s - *last_frame_s_ : 0.0;
  if (last_frame_s_ && silence_s > options_.stream_timeout_s && !stream_lost_logged_) {
    log_->warn("no NatNet frame (that advances) for {:.2f} s: agents will hover, then land", silence_s);
    stream_lost_logged_ = true;
  }
  if (now_s - last_stats_s_ >= options_.stats_period_s) {
    last_stats_s_ = now_s;
    const auto& s = client_.decoder().stats();
    log_->debug("frames {} rejected {} stale {} poses {} untracked {} frozen {} jumps {} unmapped {} invalid {} "
                "foreign datagrams {}",
                s.frames_accepted, s.rejected_total(), frames_stale_, poses_published_, untracked_, frozen_, jumps_,
                unmapped_, invalid_, client_.stats().foreign_datagrams);
  }
}

int MocapBridgeNode::run(app::StopSignal& stop) {
  last_stats_s_ = app::mono_now_s();
  while (!stop.stopped()) {
    const double now_s = app::mono_now_s();
    auto polled = client_.poll(now_s, 10);
    if (!polled) {
      if (limiter_.allow("socket")) log_->error("NatNet socket: {}", polled.error().message);
      stop.wait_for(std::chrono::milliseconds(100));
      continue;
    }
    if (polled->server_info) {
      const auto& i = *polled->server_info;
      const auto v = client_.decoder().version().value_or(i.natnet_version);
      log_->info("server '{}' {}.{}.{}.{}, NatNet {}.{} (stream parsed as {}.{})", i.app_name, i.app_version[0],
                 i.app_version[1], i.app_version[2], i.app_version[3], i.natnet_version.major,
                 i.natnet_version.minor, v.major, v.minor);
    }
    for (const auto& e : polled->rejects) {
      if (limiter_.allow(std::string("reject.") + std::string(natnet::to_string(e.reason)))) {
        log_->warn("NatNet packet rejected ({}): {}", natnet::to_string(e.reason), e.message);
      }
    }
    for (const auto& frame : polled->frames) {
      if (!publish(frame, now_s)) continue;
      if (stream_lost_logged_) log_->info("NatNet frames are back");
      stream_lost_logged_ = false;
      last_frame_s_ = now_s;
    }
    report(now_s);
  }
  const auto& s = client_.decoder().stats();
  log_->info("stopped: {} frames, {} rejected, {} stale, {} poses published, {} frozen, {} jumps", s.frames_accepted,
             s.rejected_total(), frames_stale_, poses_published_, frozen_, jumps_);
  return 0;
}

}  // namespace flock::mocap
