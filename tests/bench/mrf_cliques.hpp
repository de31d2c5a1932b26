#pragma once
// The benchmark cliques, shared by bench_controller (timing) and mrf_step_count (instruction
// counts under callgrind): the paper's 2-D case (k = 3 + leader, 31 candidates) and a 3-D case
// (131 candidates), both a follower inside a loose flock, neighbours 0.5–0.9 m away, ~0.2 m/s.

#include "flock/core/mrf_params.hpp"
#include "flock/core/types.hpp"

#include <optional>
#include <vector>

namespace flock::bench {

struct Clique {
  core::VehicleState self;
  std::vector<core::VehicleState> neighbours;
  std::optional<core::VehicleState> leader;
};

inline Clique make_clique(int dimension) {
  auto v = [](int id, double x, double y, double z, double vx, double vy) {
    core::VehicleState s;
    s.id = id;
    s.position_m = core::Vec3(x, y, z);
    s.velocity_mps = core::Vec3(vx, vy, 0.0);
    s.last_input_mps2 = core::Vec3(0.05, -0.02, 0.0);
    return s;
  };
  const double dz = dimension == 3 ? 0.2 : 0.0;
  Clique c;
  c.self = v(2, 0.0, 0.0, 1.0, 0.18, 0.02);
  c.neighbours = {v(3, 0.6, 0.1, 1.0 + dz, 0.2, 0.0), v(4, -0.2, 0.7, 1.0 - dz, 0.19, 0.03),
                  v(5, 0.3, -0.8, 1.0, 0.21, -0.01)};
  core::VehicleState leader = v(1, 0.9, 0.5, 1.0, 0.2, 0.0);
  leader.role = core::Role::kLeader;
  c.leader = leader;
  return c;
}

/// The 2-D case: paper-tuned horizon (the literal 0.15 s does the same work per step).
inline core::MrfParams params_2d() {
  core::MrfParams p;
  p.horizon_s = 0.5;
  return p;
}

/// The 3-D case: 8 directions × 3 elevations.
inline core::MrfParams params_3d() {
  core::MrfParams p;
  p.dimension = 3;
  p.horizon_s = 0.5;
  p.direction_count = 8;
  p.elevation_count = 3;
  return p;
}

}  // namespace flock::bench
