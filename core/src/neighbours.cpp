#include "flock/core/neighbours.hpp"

#include <algorithm>

namespace flock::core {

NeighbourSelection select_neighbours(const VehicleState& self, std::span<const VehicleState> others,
                                     int k, double sensing_radius_m, bool leader_within_k) {
  NeighbourSelection out;
  std::vector<std::pair<double, const VehicleState*>> by_distance;
  by_distance.reserve(others.size());
  for (const auto& o : others) {
    if (o.id == self.id) continue;
    if (o.role == Role::kLeader) {
      if (!out.has_leader) {
        out.has_leader = true;
        out.leader = o;
      }
      continue;
    }
    const double d = (o.position_m - self.position_m).norm();
    if (d <= sensing_radius_m) by_distance.emplace_back(d, &o);
  }
  if (leader_within_k && out.has_leader) --k;
  const auto count = std::min<std::size_t>(static_cast<std::size_t>(std::max(k, 0)), by_distance.size());
  std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(count),
                    by_distance.end(), [](const auto& a, const auto& b) {
                      return a.first < b.first || (a.first == b.first && a.second->id < b.second->id);
                    });
  out.followers.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.followers.push_back(*by_distance[i].second);
  return out;
}

}  // namespace flock::core
