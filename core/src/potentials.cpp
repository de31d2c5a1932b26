#include "flock/core/potentials.hpp"

#include <algorithm>
#include <cmath>

namespace flock::core {

double angle_between_rad(const Vec3& a, const Vec3& b) {
  const double na = a.norm();
  const double nb = b.norm();
  if (na < kTinyNorm || nb < kTinyNorm) return 0.0;
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0));
}

double attraction_repulsion(const MrfParams& p, double distance_m) {
  return -p.attraction_gain * std::exp(-distance_m / p.attraction_range_m) +
         p.repulsion_gain * std::exp(-distance_m / p.repulsion_range_m);
}

double alignment(const MrfParams& p, const Vec3& velocity_i_mps, const Vec3& velocity_j_mps) {
  const double travel_m = velocity_i_mps.norm() * p.horizon_s;
  return std::exp(travel_m * angle_between_rad(velocity_i_mps, velocity_j_mps) / p.alignment_scale);
}

double input_cost(const MrfParams& p, const Vec3& input_mps2, const Vec3& last_input_mps2) {
  return std::exp(input_mps2.norm() / p.input_scale) +
         std::exp(angle_between_rad(input_mps2, last_input_mps2) / p.input_turn_scale_rad);
}

double velocity_cost(const MrfParams& p, const Vec3& velocity_mps, const Vec3& leader_velocity_mps) {
  return std::exp((velocity_mps - leader_velocity_mps).norm() / p.velocity_scale_mps);
}

}  // namespace flock::core
