#include "flock/core/vasarhelyi.hpp"

#include "flock/core/potentials.hpp"

#include <cmath>
#include "flock/core/detail/param_check.hpp"

namespace flock::core {
using detail::refuse;
std::expected<void, ParamError> VasarhelyiParams::validate() const {
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!non_negative(flock_speed_mps)) return refuse("flock_speed_mps", flock_speed_mps, "must be >= 0");
  if (!(std::isfinite(max_speed_mps) && max_speed_mps > 0)) return refuse("max_speed_mps", max_speed_mps, "must be > 0");
  if (!non_negative(repulsion_range_m)) return refuse("repulsion_range_m", repulsion_range_m, "must be >= 0");
  if (!non_negative(repulsion_gain_per_s)) return refuse("repulsion_gain_per_s", repulsion_gain_per_s, "must be >= 0");
  if (!non_negative(friction_range_m)) return refuse("friction_range_m", friction_range_m, "must be >= 0");
  if (!non_negative(friction_gain)) return refuse("friction_gain", friction_gain, "must be >= 0");
  if (!non_negative(friction_slack_mps)) return refuse("friction_slack_mps", friction_slack_mps, "must be >= 0");
  if (!(std::isfinite(friction_slope_per_s) && friction_slope_per_s > 0))
    return refuse("friction_slope_per_s", friction_slope_per_s, "must be > 0");
  if (!(std::isfinite(friction_accel_mps2) && friction_accel_mps2 > 0))
    return refuse("friction_accel_mps2", friction_accel_mps2, "must be > 0");
  if (!non_negative(cohesion_range_m)) return refuse("cohesion_range_m", cohesion_range_m, "must be >= 0");
  if (!non_negative(cohesion_gain_per_s)) return refuse("cohesion_gain_per_s", cohesion_gain_per_s, "must be >= 0");
  if (!non_negative(leader_gain)) return refuse("leader_gain", leader_gain, "must be >= 0");
  return {};
}

double braking_curve(double r_m, double accel_mps2, double slope_per_s) {
  if (r_m <= 0.0) return 0.0;
  const double linear = r_m * slope_per_s;
  if (linear < accel_mps2 / slope_per_s) return linear;
  return std::sqrt(2.0 * accel_mps2 * r_m - accel_mps2 * accel_mps2 / (slope_per_s * slope_per_s));
}

std::expected<VasarhelyiController, ParamError> VasarhelyiController::create(const VasarhelyiParams& params) {
  if (auto ok = params.validate(); !ok) return std::unexpected(ok.error());
  return VasarhelyiController(params);
}

ControlOutput VasarhelyiController::step(const VehicleState& self, std::span<const VehicleState> neighbours,
                                         const std::optional<VehicleState>& leader, double dt_s) const {
  const VasarhelyiParams& p = params_;
  ControlOutput out;
  if (!detail::finite_motion(self) || !std::isfinite(dt_s) || dt_s <= 0.0) {
    out.valid = false;
    return out;
  }
  const Vec3& v_i = self.velocity_mps;
  Vec3 v_des = Vec3::Zero();
  const double speed = v_i.norm();
  if (speed > kTinyNorm) v_des += p.flock_speed_mps * v_i / speed;

  auto interact = [&](const VehicleState& other, double weight) {
    const Vec3 r = other.position_m - self.position_m;
    const double d = r.norm();
    if (d > kTinyNorm && d < p.repulsion_range_m)
      v_des -= weight * p.repulsion_gain_per_s * (p.repulsion_range_m - d) * r / d;
    const Vec3 dv = other.velocity_mps - v_i;
    const double vd = dv.norm();
    const double v_allowed =
        std::max(p.friction_slack_mps, braking_curve(d - p.friction_range_m, p.friction_accel_mps2,
                                                     p.friction_slope_per_s));
    if (vd > v_allowed) v_des += weight * p.friction_gain * (vd - v_allowed) * dv / vd;
    if (p.cohesion_gain_per_s > 0.0 && d > p.cohesion_range_m)
      v_des += weight * p.cohesion_gain_per_s * (d - p.cohesion_range_m) * r / d;
  };
  for (const auto& n : neighbours)
    if (n.id != self.id && detail::finite_motion(n)) interact(n, 1.0);
  if (leader && detail::finite_motion(*leader)) interact(*leader, p.leader_gain);

  const double n_des = v_des.norm();
  if (n_des > p.max_speed_mps) v_des *= p.max_speed_mps / n_des;
  out.velocity_cmd_mps = v_des;
  out.input_mps2 = (v_des - v_i) / dt_s;
  return out;
}

}  // namespace flock::core
