#include "flock/core/separation_guard.hpp"

#include <algorithm>

namespace flock::core {

Vec3 limit_closing_speed(const Vec3& position_m, const Vec3& velocity_cmd_mps,
                         std::span<const Vec3> passive_positions_m, const SeparationGuard& guard) {
  Vec3 v = velocity_cmd_mps;
  for (const Vec3& other : passive_positions_m) {
    if (!other.allFinite()) continue;
    const Vec3 offset = other - position_m;
    const double d = offset.norm();
    if (d < 1e-6) continue;
    const Vec3 n = offset / d;
    const double allowed_mps = std::max(0.0, d - guard.stop_distance_m) / guard.closing_time_s;
    const double closing_mps = v.dot(n);
    if (closing_mps > allowed_mps) v -= (closing_mps - allowed_mps) * n;
  }
  return v;
}

}  // namespace flock::core
