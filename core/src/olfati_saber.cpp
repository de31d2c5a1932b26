#include "flock/core/olfati_saber.hpp"

#include "flock/core/potentials.hpp"

#include <cmath>
#include <numbers>
#include "flock/core/detail/param_check.hpp"

namespace flock::core {
using detail::refuse;
double sigma_norm(const Vec3& z, double epsilon) {
  return (std::sqrt(1.0 + epsilon * z.squaredNorm()) - 1.0) / epsilon;
}

double bump(double z, double h) {
  if (z < h) return 1.0;
  if (z <= 1.0) return 0.5 * (1.0 + std::cos(std::numbers::pi * (z - h) / (1.0 - h)));
  return 0.0;
}

std::expected<void, ParamError> OlfatiSaberParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(desired_distance_m)) return refuse("desired_distance_m", desired_distance_m, "must be > 0");
  if (!(std::isfinite(range_ratio) && range_ratio > 1.0)) return refuse("range_ratio", range_ratio, "must be > 1");
  if (!positive(sigma_epsilon)) return refuse("sigma_epsilon", sigma_epsilon, "must be > 0");
  if (!(bump_h > 0.0 && bump_h < 1.0)) return refuse("bump_h", bump_h, "must be in (0, 1)");
  if (!positive(phi_a)) return refuse("phi_a", phi_a, "must be > 0");
  if (!(std::isfinite(phi_b) && phi_b >= phi_a)) return refuse("phi_b", phi_b, "must be >= phi_a");
  for (const auto& [name, v] : {std::pair{"gradient_gain", gradient_gain}, {"consensus_gain", consensus_gain},
                                {"leader_position_gain", leader_position_gain},
                                {"leader_velocity_gain", leader_velocity_gain}})
    if (!(std::isfinite(v) && v >= 0.0)) return refuse(name, v, "must be >= 0");
  if (!positive(max_input_mps2)) return refuse("max_input_mps2", max_input_mps2, "must be > 0");
  if (!positive(max_speed_mps)) return refuse("max_speed_mps", max_speed_mps, "must be > 0");
  return {};
}

std::expected<OlfatiSaberController, ParamError> OlfatiSaberController::create(const OlfatiSaberParams& params) {
  if (auto ok = params.validate(); !ok) return std::unexpected(ok.error());
  return OlfatiSaberController(params);
}

ControlOutput OlfatiSaberController::step(const VehicleState& self, std::span<const VehicleState> neighbours,
                                          const std::optional<VehicleState>& leader, double dt_s) const {
  const OlfatiSaberParams& p = params_;
  ControlOutput out;
  if (!detail::finite_motion(self) || !std::isfinite(dt_s) || dt_s <= 0.0) {
    out.valid = false;
    return out;
  }
  const double eps = p.sigma_epsilon;
  const Vec3 one(p.desired_distance_m, 0, 0), range(p.range_ratio * p.desired_distance_m, 0, 0);
  const double d_alpha = sigma_norm(one, eps);
  const double r_alpha = sigma_norm(range, eps);
  const double c = std::abs(p.phi_a - p.phi_b) / std::sqrt(4.0 * p.phi_a * p.phi_b);
  auto phi = [&](double z) {
    const double s = (z + c) / std::sqrt(1.0 + (z + c) * (z + c));
    return 0.5 * ((p.phi_a + p.phi_b) * s + (p.phi_a - p.phi_b));
  };
  Vec3 u = Vec3::Zero();
  auto alpha = [&](const VehicleState& other) {
    const Vec3 q = other.position_m - self.position_m;
    const double z = sigma_norm(q, eps);
    const double rho = bump(z / r_alpha, p.bump_h);
    if (rho <= 0.0) return;
    const Vec3 n_ij = q / std::sqrt(1.0 + eps * q.squaredNorm());
    u += p.gradient_gain * rho * phi(z - d_alpha) * n_ij;
    u += p.consensus_gain * rho * (other.velocity_mps - self.velocity_mps);
  };
  for (const auto& n : neighbours)
    if (n.id != self.id && detail::finite_motion(n)) alpha(n);
  if (leader && detail::finite_motion(*leader)) {
    alpha(*leader);
    u -= p.leader_position_gain * (self.position_m - leader->position_m);
    u -= p.leader_velocity_gain * (self.velocity_mps - leader->velocity_mps);
  }
  if (u.norm() > p.max_input_mps2) u *= p.max_input_mps2 / u.norm();
  Vec3 v_cmd = self.velocity_mps + u * dt_s;
  if (v_cmd.norm() > p.max_speed_mps) v_cmd *= p.max_speed_mps / v_cmd.norm();
  out.velocity_cmd_mps = v_cmd;
  out.input_mps2 = (v_cmd - self.velocity_mps) / dt_s;
  return out;
}

}  // namespace flock::core
