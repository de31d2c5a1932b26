#include "flock/core/metrics.hpp"

#include "flock/core/potentials.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace flock::core {

double order_of(const Vec3& v_i, std::span<const Vec3> neighbour_velocities) {
  if (neighbour_velocities.empty()) return 1.0;
  double sum = 0.0;
  for (const auto& v_j : neighbour_velocities) sum += std::cos(angle_between_rad(v_i, v_j));
  return sum / static_cast<double>(neighbour_velocities.size());
}

InstantMetrics compute_instant_metrics(std::span<const VehicleState> vehicles,
                                       std::span<const std::vector<int>> neighbour_ids,
                                       double collision_radius_m) {
  InstantMetrics m;
  const std::size_t n = vehicles.size();
  std::unordered_map<int, std::size_t> index_of;
  for (std::size_t i = 0; i < n; ++i) index_of[vehicles[i].id] = i;

  double order_sum = 0.0;
  int order_count = 0;
  std::vector<Vec3> vj;
  for (std::size_t i = 0; i < n && i < neighbour_ids.size(); ++i) {
    vj.clear();
    for (int id : neighbour_ids[i]) {
      auto it = index_of.find(id);
      if (it != index_of.end() && it->second != i) vj.push_back(vehicles[it->second].velocity_mps);
    }
    if (vj.empty()) continue;
    order_sum += order_of(vehicles[i].velocity_mps, vj);
    ++order_count;
  }
  m.order = order_count > 0 ? order_sum / order_count : 1.0;

  if (n < 2) return m;
  m.d_min_m = std::numeric_limits<double>::infinity();
  double d_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double d = (vehicles[i].position_m - vehicles[j].position_m).norm();
      nearest = std::min(nearest, d);
      if (d < 2.0 * collision_radius_m) m.unsafe = true;
    }
    m.d_min_m = std::min(m.d_min_m, nearest);
    m.d_max_m = std::max(m.d_max_m, nearest);
    d_sum += nearest;
  }
  m.d_avg_m = d_sum / static_cast<double>(n);
  return m;
}

}  // namespace flock::core
