#pragma once
// MocapBridgeNode: NatNet (Motive) -> DDS "pose". Owns the NatNetClient and the pose writers (two
// per vehicle, its pose partition and a 10 Hz copy in its cell, dds::VehiclePoseWriters; one for all with cells off);
// each tracked, mapped rigid body of a frame becomes one MocapPose sample in ENU (z up) with the
// vehicle id from the body map and the PoseTracker's velocity (velocity_valid). Frames that do not
// advance are dropped (a frozen stream goes silent); a frozen or jumping body is published with
// tracking_valid false; bodies Motive reports untracked publish nothing. Either way the agents'
// pose timeout and their hover/land failsafe take over. Rejected packets and lost streams are logged once
// per period with their reason. Runs on the caller's thread until the StopSignal fires.
// Stamps: Motive's frame timestamp mapped to this host's wall clock by the smallest offset seen
// (receipt time - frame time, allowed to creep up 1 ms/s for clock drift), so frames that the
// scheduler delivers in a burst keep their real spacing and the agents' finite-difference
// velocity does not spike; a timestamp that does not increase, or an offset jump of more than
// 0.5 s (Motive restarted), falls back to the receipt time and resynchronises.

#include "flock/common/app/logging.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/common/dds/spatial.hpp"
#include "flock/common/app/run_shell.hpp"
#include "flock/natnet/body_map.hpp"
#include "flock/mocap/pose_tracker.hpp"
#include "flock/natnet/natnet_client.hpp"

#include <spdlog/logger.h>

#include <expected>
#include <memory>
#include <string>

namespace flock::mocap {

struct MocapBridgeOptions {
  natnet::NatNetClientConfig natnet;
  natnet::BodyMap bodies;
  natnet::UpAxis up_axis = natnet::UpAxis::y;
  double mocap_rate_hz = 120.0;         ///< pose deadline = 3 mocap periods
  double stream_timeout_s = 0.5;        ///< warn when no frame arrives for this long
  double stats_period_s = 10.0;         ///< log the counters this often (debug)
  PoseTrackerParams tracking;           ///< frame advance, frozen bodies, jump gate, velocity filter
  core::CellParams cells;               ///< spatial partitions of the poses (the preset's [dds] keys)
};

class MocapBridgeNode {
 public:
  static std::expected<std::unique_ptr<MocapBridgeNode>, std::string> create(const dds::ParticipantOptions& dds,
                                                                            MocapBridgeOptions options);
  int run(app::StopSignal& stop);

 private:
  MocapBridgeNode(MocapBridgeOptions options, natnet::NatNetClient client);
  /// False: the frame was refused (it does not advance); nothing published.
  bool publish(const natnet::FrameOfData& frame, double now_s);
  static std::string_view to_string(FrameVerdict v);
  [[nodiscard]] double stamp_wall_s(const natnet::FrameOfData& frame, double rx_wall_s);
  void report(double now_s);

  MocapBridgeOptions options_;
  natnet::NatNetClient client_;
  std::shared_ptr<spdlog::logger> log_;
  std::unique_ptr<dds::Participant> participant_;
  /// Two writers per vehicle, its pose partition and its cell (dds/spatial.hpp), or one for all with cells off.
  std::optional<dds::VehiclePoseWriters> pose_writers_;
  app::RateLimiter limiter_{std::chrono::milliseconds(2000)};
  std::uint64_t poses_published_ = 0;
  std::uint64_t untracked_ = 0;
  std::uint64_t unmapped_ = 0;
  std::uint64_t invalid_ = 0;
  std::uint64_t frames_stale_ = 0;
  std::uint64_t frozen_ = 0;
  std::uint64_t jumps_ = 0;
  PoseTracker tracker_;
  std::uint64_t foreign_reported_ = 0;
  std::optional<double> last_frame_s_;
  double last_stats_s_ = 0.0;
  bool stream_lost_logged_ = false;
  std::optional<double> clock_offset_s_;     ///< wall - Motive time, the smallest seen (see above)
  std::optional<double> last_frame_time_s_;  ///< Motive time of the previous frame
  double last_rx_wall_s_ = 0.0;
};

}  // namespace flock::mocap
