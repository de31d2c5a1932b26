#include "flock/core/separation_guard.hpp"

#include <algorithm>

namespace flock::core {

Vec3 limit_closing_speed(const Vec3& position_m, const Vec3& velocity_cmd_mps, std::span<const Airframe> airframes,
                         const SeparationGuard& guard) {
  Vec3 v = velocity_cmd_mps;
  for (const Airframe& other : airframes) {
    if (!other.position_m.allFinite() || !other.velocity_mps.allFinite()) continue;
    const Vec3 offset = other.position_m - position_m;
    const double d = offset.norm();
    if (d < 1e-6) continue;
    const Vec3 n = offset / d;
    const double allowed_mps =
        other.velocity_mps.dot(n) + std::max(0.0, d - guard.stop_distance_m) / guard.closing_time_s;
    const double closing_mps = v.dot(n);
    if (closing_mps > allowed_mps) v -= (closing_mps - allowed_mps) * n;
  }
  return v;
}

Vec3 limit_closing_speed(const Vec3& position_m, const Vec3& velocity_cmd_mps,
                         std::span<const Vec3> passive_positions_m, const SeparationGuard& guard) {
  std::vector<Airframe> airframes;
  airframes.reserve(passive_positions_m.size());
  for (const Vec3& p : passive_positions_m) airframes.push_back({p, Vec3::Zero()});
  return limit_closing_speed(position_m, velocity_cmd_mps, airframes, guard);
}

}  // namespace flock::core
