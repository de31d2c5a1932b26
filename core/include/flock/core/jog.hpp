#pragma once
// Operator jog under separation: the velocity an operator asked for, limited to what the swarm's
// own controller may command. The request is clamped to max_speed_mps, and for every other vehicle
// nearer than keep_out_m the component of the velocity that closes on it is removed, so a jog can
// slide past or away from a neighbour but never into it. Pure: no clock, no I/O.

#include "flock/core/types.hpp"

#include <span>

namespace flock::core {

Vec3 jog_velocity(const Vec3& request_mps, const VehicleState& self, std::span<const VehicleState> others,
                  double max_speed_mps, double keep_out_m);

}  // namespace flock::core
