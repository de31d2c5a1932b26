#include "flock/core/candidates.hpp"

#include <cmath>
#include <numbers>

namespace flock::core {

int magnitude_count(const MrfParams& p) {
  return static_cast<int>(std::floor(p.max_input_mps2 / p.input_step_mps2 + 1e-9));
}

std::vector<Vec3> make_candidates(const MrfParams& p) {
  const int n_u = magnitude_count(p);
  const double theta_min = 2.0 * std::numbers::pi / p.direction_count;
  std::vector<Vec3> out;
  out.emplace_back(Vec3::Zero());
  for (int m = 1; m <= n_u; ++m) {
    const double u = m * p.input_step_mps2;
    if (p.dimension == 2) {
      for (int j = 1; j <= p.direction_count; ++j) {
        const double x = j * theta_min;
        out.emplace_back(u * std::sin(x), u * std::cos(x), 0.0);
      }
      continue;
    }
    for (int e = 1; e <= p.elevation_count; ++e) {
      const double elevation = -std::numbers::pi / 2 + e * std::numbers::pi / (p.elevation_count + 1);
      for (int j = 1; j <= p.direction_count; ++j) {
        const double x = j * theta_min;
        out.emplace_back(u * std::cos(elevation) * std::sin(x), u * std::cos(elevation) * std::cos(x),
                         u * std::sin(elevation));
      }
    }
    out.emplace_back(0.0, 0.0, u);
    out.emplace_back(0.0, 0.0, -u);
  }
  return out;
}

}  // namespace flock::core
