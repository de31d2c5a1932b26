#pragma once
// The paper's flight metrics (algorithm.md §9, Section sec:Experiment). Pure functions of one
// instant; time aggregation (effort, path length, windows) is done by MetricsAccumulator.

#include "flock/core/types.hpp"

#include <span>
#include <vector>

namespace flock::core {

struct InstantMetrics {
  double order = 1.0;        ///< mean over vehicles with neighbours of mean cos∠(v_i, v_j)
  double d_min_m = 0.0;      ///< min over i of the nearest-other distance
  double d_avg_m = 0.0;      ///< mean over i of the nearest-other distance
  double d_max_m = 0.0;      ///< max over i of the nearest-other distance
  bool unsafe = false;       ///< some pair closer than 2·r_coll
};

/// `neighbour_ids[i]` lists the ids (not indices) of vehicle i's neighbours; vehicles with an
/// empty list (the leader) do not enter the order mean. A zero velocity has angle 0 to anything.
/// The nearest-other distances and unsafe pairs come from a UniformGrid (spatial_grid.hpp): the
/// all-pairs values, in O(N).
InstantMetrics compute_instant_metrics(std::span<const VehicleState> vehicles,
                                       std::span<const std::vector<int>> neighbour_ids,
                                       double collision_radius_m);

/// Order term for one vehicle: mean cos∠(v_i, v_j) over its neighbours (1 when it has none).
double order_of(const Vec3& v_i, std::span<const Vec3> neighbour_velocities);

}  // namespace flock::core
