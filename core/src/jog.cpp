#include "flock/core/jog.hpp"

#include <cmath>

namespace flock::core {

Vec3 jog_velocity(const Vec3& request_mps, const VehicleState& self, std::span<const VehicleState> others,
                  double max_speed_mps, double keep_out_m) {
  if (!request_mps.allFinite() || !(max_speed_mps > 0.0)) return Vec3::Zero();
  Vec3 v = request_mps;
  if (v.norm() > max_speed_mps) v *= max_speed_mps / v.norm();
  // Two passes: removing the closing component towards one neighbour can create one towards another.
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& o : others) {
      const Vec3 d = o.position_m - self.position_m;
      const double dist = d.norm();
      if (!(dist < keep_out_m) || dist <= 0.0) continue;
      const Vec3 e = d / dist;
      const double closing = v.dot(e);
      if (closing > 0.0) v -= closing * e;
    }
  }
  for (const auto& o : others) {
    const Vec3 d = o.position_m - self.position_m;
    if (d.norm() < keep_out_m && v.dot(d) > 1e-12) return Vec3::Zero();  // boxed in: hover
  }
  return v;
}

}  // namespace flock::core
