#include "flock/core/velocity_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace flock::core {
namespace {

struct Cov {
  double xx, xv, vv;
};

Cov predict_cov(const Cov& c, double dt, double q) {
  return Cov{c.xx + 2.0 * dt * c.xv + dt * dt * c.vv + q * dt * dt * dt / 3.0, c.xv + dt * c.vv + q * dt * dt / 2.0,
             c.vv + q * dt};
}

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

/// The NIS of a 3-axis innovation when the model holds (chi-square, 3 degrees of freedom).
constexpr double kExpectedNis = 3.0;
/// One innovation moves the long-run level by at most this many times the level: a manoeuvre or
/// an outlier must not teach the filter that the camera is noisy.
constexpr double kNisLevelClip = 10.0;

}  // namespace

std::expected<void, ParamError> validate(const VelocityEstimatorParams& p) {
  const auto bad = [](const char* field, double v) {
    return std::unexpected(ParamError{field, "must be finite and > 0, got " + std::to_string(v)});
  };
  if (!positive_finite(p.position_noise_m)) return bad("position_noise_m", p.position_noise_m);
  if (!positive_finite(p.acceleration_psd_m2ps3)) return bad("acceleration_psd_m2ps3", p.acceleration_psd_m2ps3);
  if (!positive_finite(p.max_speed_mps)) return bad("max_speed_mps", p.max_speed_mps);
  if (!positive_finite(p.reinit_after_s)) return bad("reinit_after_s", p.reinit_after_s);
  if (!positive_finite(p.initial_speed_sd_mps)) return bad("initial_speed_sd_mps", p.initial_speed_sd_mps);
  if (!std::isfinite(p.manoeuvre_nis_ratio) || p.manoeuvre_nis_ratio < 0.0 ||
      (p.manoeuvre_nis_ratio > 0.0 && p.manoeuvre_nis_ratio <= 1.0)) {
    return std::unexpected(ParamError{"manoeuvre_nis_ratio", "must be 0 (off) or finite and > 1, got " +
                                                                 std::to_string(p.manoeuvre_nis_ratio)});
  }
  if (!positive_finite(p.manoeuvre_psd_m2ps3)) return bad("manoeuvre_psd_m2ps3", p.manoeuvre_psd_m2ps3);
  if (!positive_finite(p.manoeuvre_window_s)) return bad("manoeuvre_window_s", p.manoeuvre_window_s);
  if (!positive_finite(p.noise_window_s)) return bad("noise_window_s", p.noise_window_s);
  return {};
}

AlphaBetaGains steady_state_gains(const VelocityEstimatorParams& p, double pose_rate_hz) {
  const double dt = 1.0 / pose_rate_hz;
  const double r = p.position_noise_m * p.position_noise_m;
  Cov c{r, 0.0, p.initial_speed_sd_mps * p.initial_speed_sd_mps};
  AlphaBetaGains g;
  for (int i = 0; i < 20000; ++i) {
    c = predict_cov(c, dt, p.acceleration_psd_m2ps3);
    const double s = c.xx + r;
    const double kx = c.xx / s;
    const double kv = c.xv / s;
    c = Cov{(1.0 - kx) * c.xx, (1.0 - kx) * c.xv, c.vv - kv * c.xv};
    g = AlphaBetaGains{kx, kv * dt};
  }
  return g;
}

VelocityEstimator::VelocityEstimator(const VelocityEstimatorParams& params) : params_(params) {
  if (auto ok = validate(params); !ok) {
    throw std::invalid_argument("VelocityEstimatorParams." + ok.error().field + ": " + ok.error().message);
  }
}

void VelocityEstimator::reset() {
  last_stamp_s_.reset();
  nis_level_ = kExpectedNis;
  manoeuvre_updates_ = 0;
  position_m_.setZero();
  velocity_mps_.setZero();
}

void VelocityEstimator::start(double stamp_s, const Vec3& position_m) {
  position_m_ = position_m;
  velocity_mps_.setZero();
  p_xx_ = params_.position_noise_m * params_.position_noise_m;
  p_xv_ = 0.0;
  p_vv_ = params_.initial_speed_sd_mps * params_.initial_speed_sd_mps;
  nis_short_ = 0.0;
  last_stamp_s_ = stamp_s;
}

std::optional<Vec3> VelocityEstimator::predict(double stamp_s) const {
  if (!last_stamp_s_ || !std::isfinite(stamp_s) || stamp_s - *last_stamp_s_ > params_.reinit_after_s) {
    return std::nullopt;
  }
  return position_m_ + velocity_mps_ * (stamp_s - *last_stamp_s_);
}

bool VelocityEstimator::update(double stamp_s, const Vec3& position_m) {
  if (!std::isfinite(stamp_s) || !position_m.allFinite()) return false;
  if (last_stamp_s_ && stamp_s <= *last_stamp_s_) return false;
  if (!last_stamp_s_ || stamp_s - *last_stamp_s_ > params_.reinit_after_s) {
    start(stamp_s, position_m);
    return true;
  }
  const double dt = stamp_s - *last_stamp_s_;
  const double r = params_.position_noise_m * params_.position_noise_m;
  const Cov previous{p_xx_, p_xv_, p_vv_};
  Cov c = predict_cov(previous, dt, params_.acceleration_psd_m2ps3);
  const Vec3 predicted = position_m_ + velocity_mps_ * dt;
  const Vec3 innovation = position_m - predicted;
  if (params_.manoeuvre_nis_ratio > 0.0) {
    const double nis = innovation.squaredNorm() / (c.xx + r);
    const double short_keep = std::exp(-dt / params_.manoeuvre_window_s);
    nis_short_ = short_keep * nis_short_ + (1.0 - short_keep) * nis;
    const double level = std::max(kExpectedNis, nis_level_);
    if (nis_short_ > params_.manoeuvre_nis_ratio * level &&
        params_.manoeuvre_psd_m2ps3 > params_.acceleration_psd_m2ps3) {
      c = predict_cov(previous, dt, params_.manoeuvre_psd_m2ps3);
      ++manoeuvre_updates_;
    }
    const double level_keep = std::exp(-dt / params_.noise_window_s);
    nis_level_ = level_keep * nis_level_ + (1.0 - level_keep) * std::min(nis, kNisLevelClip * level);
  }
  const double s = c.xx + r;
  const double kx = c.xx / s;
  const double kv = c.xv / s;
  position_m_ = predicted + kx * innovation;
  velocity_mps_ += kv * innovation;
  p_xx_ = (1.0 - kx) * c.xx;
  p_xv_ = (1.0 - kx) * c.xv;
  p_vv_ = c.vv - kv * c.xv;
  if (const double speed = velocity_mps_.norm(); speed > params_.max_speed_mps) {
    velocity_mps_ *= params_.max_speed_mps / speed;
  }
  last_stamp_s_ = stamp_s;
  return true;
}

}  // namespace flock::core
