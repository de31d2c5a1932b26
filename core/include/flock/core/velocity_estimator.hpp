#pragma once
// VelocityEstimator: position and velocity of one body from noisy position fixes (motion
// capture), a constant-velocity Kalman filter with white-acceleration process noise. The three
// axes share one 2x2 covariance (same noise, same sample times), so each axis runs the same gains.
// The gains follow from the sample interval (measured from the stamps, nominally 1 / pose rate),
// the position noise (position_noise_m, 1 sigma) and the manoeuvre level (acceleration_psd).
// A steady filter is quiet and slow, a fast one noisy: at 120 Hz and 1 mm, 0.001 m^2/s^3 gives
// about 0.4 cm/s RMS velocity noise per axis and 75 ms mean lag after a velocity step; 0.007 gives
// 0.9 cm/s and 45 ms (steady-state gains alpha 0.30, beta 0.053). So the filter also detects
// manoeuvres (Bar-Shalom's adaptive process noise): the normalised innovation squared (NIS,
// |innovation|^2 / S, 3 on average for 3 axes when the model holds), averaged over
// manoeuvre_window_s, is compared with its own long-run level (averaged over noise_window_s, so a
// camera noisier than position_noise_m says does not look like a manoeuvre). Where it exceeds that
// level manoeuvre_nis_ratio times, the update uses manoeuvre_psd instead. A velocity step is then
// followed within about 15 ms (1 mm, 120 Hz) while a steady body keeps the quiet filter's noise
// (docs/mocap.md, "Velocity"). manoeuvre_nis_ratio = 0 turns the detector off.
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
  double manoeuvre_nis_ratio = 3.0;      ///< short-window NIS above this times its long-run level: a manoeuvre; 0: off
  double manoeuvre_psd_m2ps3 = 0.2;      ///< process noise of an update during a manoeuvre
  double manoeuvre_window_s = 0.04;      ///< time constant of the short NIS average
  double noise_window_s = 4.0;           ///< time constant of the long-run NIS level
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
  /// Updates made with the manoeuvre process noise since construction or reset().
  [[nodiscard]] long manoeuvre_updates() const { return manoeuvre_updates_; }

 private:
  void start(double stamp_s, const Vec3& position_m);

  VelocityEstimatorParams params_;
  Vec3 position_m_ = Vec3::Zero();
  Vec3 velocity_mps_ = Vec3::Zero();
  double p_xx_ = 0.0;  ///< covariance, per axis: position variance (m^2)
  double p_xv_ = 0.0;  ///< position-velocity covariance (m^2/s)
  double p_vv_ = 0.0;  ///< velocity variance (m^2/s^2)
  std::optional<double> last_stamp_s_;
  double nis_short_ = 0.0;  ///< NIS averaged over manoeuvre_window_s (this track)
  double nis_level_ = 3.0;  ///< NIS averaged over noise_window_s (kept across tracks: the camera's, not the body's)
  long manoeuvre_updates_ = 0;
};

}  // namespace flock::core
