#include "mocap_bridge_node.hpp"

#include "flock/common/dds/clock.hpp"
#include "flock/common/dds/logging.hpp"

#include <algorithm>
#include <cmath>

namespace flock::mocap {

std::expected<std::unique_ptr<MocapBridgeNode>, std::string> MocapBridgeNode::create(
    const dds::ParticipantOptions& dds_options, MocapBridgeOptions options) {
  if (options.bodies.empty()) return std::unexpected(std::string("no --body RIGID_BODY:VEHICLE mapping given"));
  if (options.mocap_rate_hz <= 0.0) return std::unexpected(std::string("--mocap-rate-hz must be > 0"));
  auto client = natnet::NatNetClient::create(options.natnet);
  if (!client) return std::unexpected("NatNet client: " + client.error().message);
  std::unique_ptr<MocapBridgeNode> self(new MocapBridgeNode(std::move(options), std::move(*client)));
  auto participant = dds::Participant::create(dds_options);
  if (!participant) return std::unexpected(participant.error().message);
  self->participant_ = std::move(*participant);
  auto writer = self->participant_->make_writer<msg::MocapPose>(dds::with_deadline(3.0 / self->options_.mocap_rate_hz));
  if (!writer) return std::unexpected(writer.error().message);
  self->pose_writer_ = *writer;
  const auto& n = self->options_.natnet;
  self->log_->info("NatNet server {} command port {}, {} (data port {}, group {}), {} bodies, {}-up", n.server_ip,
                   n.command_port, n.unicast ? "unicast" : "multicast", n.data_port, n.multicast_group,
                   self->options_.bodies.size(), self->options_.up_axis == natnet::UpAxis::y ? "Y" : "Z");
  return self;
}

MocapBridgeNode::MocapBridgeNode(MocapBridgeOptions options, natnet::NatNetClient client)
    : options_(std::move(options)), client_(std::move(client)), log_(dds::make_logger("mocap_bridge")) {}

void MocapBridgeNode::publish(const natnet::FrameOfData& frame) {
  const auto extraction = natnet::extract_poses(frame, options_.bodies, options_.up_axis);
  untracked_ += extraction.untracked;
  unmapped_ += extraction.unmapped;
  invalid_ += extraction.invalid;
  if (extraction.untracked > 0 && limiter_.allow("untracked")) {
    log_->warn("frame {}: {} mapped rigid bodies not tracked; no pose published for them", frame.frame_number,
               extraction.untracked);
  }
  const double rx_wall_s = static_cast<double>(dds::wall_now_ns()) * 1e-9;
  const auto stamp_ns = static_cast<std::int64_t>(std::llround(stamp_wall_s(frame, rx_wall_s) * 1e9));
  for (const auto& pose : extraction.poses) {
    msg::MocapPose sample;
    sample.id(static_cast<std::uint32_t>(pose.vehicle_id));
    sample.stamp_ns(stamp_ns);
    sample.position_enu_m().x(pose.position_enu_m.x);
    sample.position_enu_m().y(pose.position_enu_m.y);
    sample.position_enu_m().z(pose.position_enu_m.z);
    sample.orientation().x(pose.orientation_enu.x);
    sample.orientation().y(pose.orientation_enu.y);
    sample.orientation().z(pose.orientation_enu.z);
    sample.orientation().w(pose.orientation_enu.w);
    sample.tracking_valid(true);
    sample.velocity_valid(false);
    if (pose_writer_.write(sample)) {
      ++poses_published_;
    } else if (limiter_.allow("write")) {
      log_->error("pose write failed for vehicle {}", pose.vehicle_id);
    }
  }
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
    log_->warn("no NatNet frame for {:.2f} s: agents will hover, then land", silence_s);
    stream_lost_logged_ = true;
  }
  if (now_s - last_stats_s_ >= options_.stats_period_s) {
    last_stats_s_ = now_s;
    const auto& s = client_.decoder().stats();
    log_->debug("frames {} rejected {} poses {} untracked {} unmapped {} invalid {} foreign datagrams {}",
                s.frames_accepted, s.rejected_total(), poses_published_, untracked_, unmapped_, invalid_,
                client_.stats().foreign_datagrams);
  }
}

int MocapBridgeNode::run(dds::StopSignal& stop) {
  last_stats_s_ = dds::mono_now_s();
  while (!stop.stopped()) {
    const double now_s = dds::mono_now_s();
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
      if (stream_lost_logged_) log_->info("NatNet frames are back");
      stream_lost_logged_ = false;
      last_frame_s_ = now_s;
      publish(frame);
    }
    report(now_s);
  }
  const auto& s = client_.decoder().stats();
  log_->info("stopped: {} frames, {} rejected, {} poses published", s.frames_accepted, s.rejected_total(),
             poses_published_);
  return 0;
}

}  // namespace flock::mocap
