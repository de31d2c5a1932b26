#pragma once
// VelocityEstimator: position and velocity of one body from noisy position fixes (motion
// capture), a constant-velocity Kalman filter with white-acceleration process noise. The three
// axes share one 2x2 covariance (same noise, same sample times), so each axis runs the same gains.
// The gains follow from the sample interval (measured from the stamps, nominally 1 / pose rate),
// the position noise (position_noise_m, 1 sigma) and the manoeuvre level (acceleration_psd): at
// 120 Hz and 1 mm, the default 0.001 m^2/s^3 gives about 0.4 cm/s RMS velocity noise per axis and
// 70 ms mean lag after a velocity step; 0.007 gives 0.9 cm/s and 45 ms (steady-state gains alpha
// 0.30, beta 0.053). The default is the flight's choice: the swarm forms with 1 and 2 mm of noise at
// 0.001 and fails to at 0.007 (docs/mocap.md, "Velocity").
// The velocity estimate is clamped to max_speed_mps. A fix whose stamp does not advance is refused;
// a fix after a gap longer than reinit_after_s starts a new track (velocity 0). Time is an argument;
// no clocks, no logging. It does not gate outliers: the caller compares predict() with the fix.

#include "flock/core/types.hpp"

#include <expected>
#include <optional>

namespace flock::core {

struct VelocityEstimatorParams {
  double position_noise_m = 1e-3;        ///< 1-sigma white noise of a position fix
  double acceleration_psd_m2ps3 = 0.001; ///< process noise: white acceleration spectral density
  double max_speed_mps = 5.0;            ///< the velocity estimate is clamped to this norm
  double reinit_after_s = 0.5;           ///< no fix for this long: the next one starts a new track
  double initial_speed_sd_mps = 1.0;     ///< velocity uncertainty of a new track (1 sigma)
};

/// Refuses non-finite or non-positive values, naming the field.
[[nodiscard]] std::expected<void, ParamError> validate(const VelocityEstimatorParams& p);

/// Steady-state alpha (position) and beta (velocity, as beta = K_v * T) gains at a fixed
/// sample interval: what the filter converges to at a steady pose rate.
struct AlphaBetaGains {
  double alpha = 0.0;
  double beta = 0.0;
};
[[nodiscard]] AlphaBetaGains steady_state_gains(const VelocityEstimatorParams& p, double pose_rate_hz);

class VelocityEstimator {
 public:
  /// Params must pass validate() (checked with an exception: a programming error otherwise).
  explicit VelocityEstimator(const VelocityEstimatorParams& params);

  /// Folds in one position fix. Returns false (and changes nothing) when stamp_s is not finite
  /// or does not advance past the previous fix.
  bool update(double stamp_s, const Vec3& position_m);
  /// Where the track expects the body at stamp_s (constant velocity); nullopt without a live
  /// track (none yet, or the last fix older than reinit_after_s).
  [[nodiscard]] std::optional<Vec3> predict(double stamp_s) const;
  /// Forgets the track; the next fix starts a new one.
  void reset();

  [[nodiscard]] bool initialised() const { return last_stamp_s_.has_value(); }
  [[nodiscard]] const Vec3& position_m() const { return position_m_; }
  [[nodiscard]] const Vec3& velocity_mps() const { return velocity_mps_; }
  [[nodiscard]] std::optional<double> last_stamp_s() const { return last_stamp_s_; }
  [[nodiscard]] const VelocityEstimatorParams& params() const { return params_; }

 private:
  void start(double stamp_s, const Vec3& position_m);

  VelocityEstimatorParams params_;
  Vec3 position_m_ = Vec3::Zero();
  Vec3 velocity_mps_ = Vec3::Zero();
  double p_xx_ = 0.0;  ///< covariance, per axis: position variance (m^2)
  double p_xv_ = 0.0;  ///< position-velocity covariance (m^2/s)
  double p_vv_ = 0.0;  ///< velocity variance (m^2/s^2)
  std::optional<double> last_stamp_s_;
};

}  // namespace flock::core
