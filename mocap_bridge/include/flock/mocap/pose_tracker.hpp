#pragma once
// PoseTracker: what flock-mocap-bridge believes of the NatNet stream, frame by frame and body by
// body, before anything is published. Pure (no sockets, no clocks, no logging); times are
// arguments: Motive's frame timestamp for the motion, the receipt time for the stream timeout.
// - Frames must advance: a frame whose frame number or Motive timestamp does not move past the
//   last accepted frame is refused (a frozen or replayed Motive stream). With no accepted frame
//   for stream_restart_s (receipt time), a refused frame that advances on the one received just
//   before it is taken as a new start (Motive restarted, its numbers went back) and every track
//   starts over; a frame repeated for ever never is, and a stall (frames that still advance on
//   the last accepted one) keeps every track and its jump gate.
// - A body whose position and orientation stay bit-identical for frozen_body_s of Motive time is
//   frozen (a live solve always jitters): reported untracked until its pose moves again.
// - Jump gate: a fix farther than jump_gate_m + max_speed_mps * dt (dt: since the body's previous
//   fix, so the gate does not widen while fixes are refused) from where the body's track predicts
//   it (a marker swap) is refused and the body reported untracked. A body refused for longer than
//   the estimator's reinit_after_s starts a new track wherever Motive puts it.
// - Velocity: one core::VelocityEstimator per body (constant-velocity Kalman filter, clamped).

#include "flock/core/types.hpp"
#include "flock/core/velocity_estimator.hpp"

#include <array>
#include <cstdint>
#include <expected>
#include <map>
#include <optional>

namespace flock::mocap {

struct PoseTrackerParams {
  core::VelocityEstimatorParams estimator{.reinit_after_s = 1.0};  ///< core's defaults otherwise
  double jump_gate_m = 0.1;        ///< allowed distance from the prediction on top of max speed * frame dt
  double frozen_body_s = 0.25;     ///< identical pose this long: frozen; 0 turns the check off
  double stream_restart_s = 0.5;   ///< no accepted frame this long: the next frame starts over
};

/// Refuses a bad value, naming the field and the value.
[[nodiscard]] std::expected<void, core::ParamError> validate(const PoseTrackerParams& p);

enum class FrameVerdict { kAccepted, kFrameNumberNotAdvancing, kTimeNotAdvancing };
enum class BodyVerdict { kTracked, kFrozen, kJump };

struct BodyUpdate {
  BodyVerdict verdict = BodyVerdict::kTracked;
  core::Vec3 velocity_mps = core::Vec3::Zero();  ///< the track's estimate (tracked only)
  double jump_m = 0.0;                           ///< distance from the prediction (kJump)
  double gate_m = 0.0;                           ///< the gate it was compared with (kJump)
  bool track_restarted = false;                  ///< tracked, and a new track replaced an old one
};

class PoseTracker {
 public:
  /// Params must pass validate() (checked with an exception).
  explicit PoseTracker(const PoseTrackerParams& params);

  /// Call once per frame, before its bodies.
  [[nodiscard]] FrameVerdict accept_frame(std::int32_t frame_number, double timestamp_s, double rx_s);
  /// One mapped body that Motive reports tracked, in an accepted frame.
  [[nodiscard]] BodyUpdate update_body(int vehicle_id, double timestamp_s, const core::Vec3& position_m,
                                       const std::array<double, 4>& orientation_xyzw);
  [[nodiscard]] const PoseTrackerParams& params() const { return params_; }

 private:
  struct Body {
    core::VelocityEstimator estimator;
    std::optional<core::Vec3> last_position_m;
    std::array<double, 4> last_orientation{};
    double unchanged_since_s = 0.0;  ///< Motive time the current (repeated) pose first came
    std::optional<double> last_fix_s;  ///< Motive time of the previous fix, accepted or not
  };

  PoseTrackerParams params_;
  std::map<int, Body> bodies_;
  std::optional<std::int32_t> last_frame_number_;
  std::optional<double> last_frame_time_s_;
  double last_accepted_rx_s_ = 0.0;
  std::optional<std::int32_t> previous_frame_number_;  ///< the frame received before, accepted or not
  std::optional<double> previous_frame_time_s_;
};

}  // namespace flock::mocap
