#include "flock/core/metrics.hpp"

#include "flock/core/potentials.hpp"
#include "flock/core/spatial_grid.hpp"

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
  // Nearest-other distances and unsafe pairs from a grid (spatial_grid.hpp): the same distances
  // and comparisons as a scan of every pair, in O(N) instead of O(N²).
  std::vector<Vec3> positions_m(n);
  for (std::size_t i = 0; i < n; ++i) positions_m[i] = vehicles[i].position_m;
  const UniformGrid grid(positions_m);
  const double unsafe_below_m = 2.0 * collision_radius_m;
  std::vector<GridHit> hits;
  m.d_min_m = std::numeric_limits<double>::infinity();
  double d_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    grid.nearest(positions_m[i], 2, hits);  // itself and the nearest other (ties included)
    for (const auto& h : hits)
      if (h.index != i) nearest = std::min(nearest, h.distance_m);
    if (!m.unsafe) {
      grid.within(positions_m[i], unsafe_below_m, hits);
      for (const auto& h : hits)
        if (h.index != i && h.distance_m < unsafe_below_m) m.unsafe = true;
    }
    m.d_min_m = std::min(m.d_min_m, nearest);
    m.d_max_m = std::max(m.d_max_m, nearest);
    d_sum += nearest;
  }
  m.d_avg_m = d_sum / static_cast<double>(n);
  return m;
}

}  // namespace flock::core
