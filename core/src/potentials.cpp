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
  return attraction_repulsion(PairPotential<double>(p), distance_m);
}

double separation_energy(const MrfParams& p, double distance_m) {
  return separation_energy(PairPotential<double>(p), distance_m);
}

double alignment(const MrfParams& p, const Vec3& velocity_i_mps, const Vec3& velocity_j_mps) {
  const PairPotential<double> k(p);
  return alignment_from_angle(angle_between_rad(velocity_i_mps, velocity_j_mps),
                              alignment_rate_per_rad(k, velocity_i_mps.norm()));
}

double input_cost(const MrfParams& p, const Vec3& input_mps2, const Vec3& last_input_mps2) {
  return input_magnitude_cost(p, input_mps2.norm()) +
         input_turn_cost(p, angle_between_rad(input_mps2, last_input_mps2));
}

double velocity_cost(const MrfParams& p, const Vec3& velocity_mps, const Vec3& leader_velocity_mps) {
  return velocity_error_cost(p, (velocity_mps - leader_velocity_mps).norm());
}

}  // namespace flock::core
