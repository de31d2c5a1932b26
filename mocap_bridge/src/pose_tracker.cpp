#include "flock/mocap/pose_tracker.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flock::mocap {

std::expected<void, core::ParamError> validate(const PoseTrackerParams& p) {
  if (auto ok = core::validate(p.estimator); !ok) return ok;
  const auto bad = [](const char* field, double v, const char* rule) {
    return std::unexpected(core::ParamError{field, std::string("must be ") + rule + ", got " + std::to_string(v)});
  };
  if (!(std::isfinite(p.jump_gate_m) && p.jump_gate_m > 0.0)) return bad("jump_gate_m", p.jump_gate_m, "finite and > 0");
  if (!(std::isfinite(p.frozen_body_s) && p.frozen_body_s >= 0.0)) {
    return bad("frozen_body_s", p.frozen_body_s, "finite and >= 0");
  }
  if (!(std::isfinite(p.stream_restart_s) && p.stream_restart_s > 0.0)) {
    return bad("stream_restart_s", p.stream_restart_s, "finite and > 0");
  }
  return {};
}

PoseTracker::PoseTracker(const PoseTrackerParams& params) : params_(params) {
  if (auto ok = validate(params); !ok) {
    throw std::invalid_argument("PoseTrackerParams." + ok.error().field + ": " + ok.error().message);
  }
}

FrameVerdict PoseTracker::accept_frame(std::int32_t frame_number, double timestamp_s, double rx_s) {
  const bool advances_on_previous = previous_frame_number_ && frame_number > *previous_frame_number_ &&
                                    previous_frame_time_s_ && timestamp_s > *previous_frame_time_s_;
  previous_frame_number_ = frame_number;
  previous_frame_time_s_ = timestamp_s;
  if (!std::isfinite(timestamp_s)) return FrameVerdict::kTimeNotAdvancing;
  const bool advances = (!last_frame_number_ || frame_number > *last_frame_number_) &&
                        (!last_frame_time_s_ || timestamp_s > *last_frame_time_s_);
  if (!advances && last_frame_number_ && rx_s - last_accepted_rx_s_ > params_.stream_restart_s &&
      advances_on_previous) {
    last_frame_number_.reset();
    last_frame_time_s_.reset();
    bodies_.clear();
  }
  if (last_frame_number_ && frame_number <= *last_frame_number_) return FrameVerdict::kFrameNumberNotAdvancing;
  if (last_frame_time_s_ && timestamp_s <= *last_frame_time_s_) return FrameVerdict::kTimeNotAdvancing;
  last_frame_number_ = frame_number;
  last_frame_time_s_ = timestamp_s;
  last_accepted_rx_s_ = rx_s;
  return FrameVerdict::kAccepted;
}

BodyUpdate PoseTracker::update_body(int vehicle_id, double timestamp_s, const core::Vec3& position_m,
                                    const std::array<double, 4>& orientation_xyzw) {
  auto it = bodies_.find(vehicle_id);
  if (it == bodies_.end()) {
    it = bodies_.emplace(vehicle_id, Body{core::VelocityEstimator{params_.estimator}, {}, {}, 0.0, {}}).first;
  }
  Body& b = it->second;
  BodyUpdate out;
  const double since_last_fix_s = b.last_fix_s ? timestamp_s - *b.last_fix_s : 0.0;
  b.last_fix_s = timestamp_s;
  const bool unchanged = b.last_position_m && *b.last_position_m == position_m && b.last_orientation == orientation_xyzw;
  if (!unchanged) {
    b.unchanged_since_s = timestamp_s;
    b.last_position_m = position_m;
    b.last_orientation = orientation_xyzw;
  } else if (params_.frozen_body_s > 0.0 && timestamp_s - b.unchanged_since_s >= params_.frozen_body_s) {
    out.verdict = BodyVerdict::kFrozen;
    return out;
  }
  const auto& est = b.estimator;
  if (const auto predicted = est.predict(timestamp_s)) {
    out.jump_m = (position_m - *predicted).norm();
    out.gate_m = params_.jump_gate_m + params_.estimator.max_speed_mps * since_last_fix_s;
    if (out.jump_m > out.gate_m) {
      out.verdict = BodyVerdict::kJump;
      return out;
    }
  } else {
    out.track_restarted = est.initialised();
  }
  if (!b.estimator.update(timestamp_s, position_m)) {
    // Cannot happen after accept_frame (time advances); treat like a restart of the track.
    b.estimator.reset();
    (void)b.estimator.update(timestamp_s, position_m);
  }
  out.velocity_mps = b.estimator.velocity_mps();
  return out;
}

}  // namespace flock::mocap
