#pragma once
// Neighbour selection (algorithm.md §2): the k nearest other followers by current distance,
// optionally capped by a sensing radius, plus the leader, which is always a neighbour. With
// leader_within_k the leader takes one of the k places (the paper's "at most k neighbours").

#include "flock/core/types.hpp"

#include <limits>
#include <span>
#include <vector>

namespace flock::core {

struct NeighbourSelection {
  std::vector<VehicleState> followers;  ///< nearest first; never contains self or the leader
  bool has_leader = false;
  VehicleState leader;
};

/// `others` may contain self (skipped by id) and the leader (recognised by role). Ties in distance
/// go to the lower id, so the result is deterministic.
NeighbourSelection select_neighbours(const VehicleState& self, std::span<const VehicleState> others,
                                     int k, double sensing_radius_m =
                                                std::numeric_limits<double>::infinity(),
                                     bool leader_within_k = false);

}  // namespace flock::core
