#pragma once
// Plain state types shared by every controller. Units: metres, seconds, ENU world frame.
// In 2-D runs the z components are kept at 0; every vector is 3-D so one code path serves both.

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace flock::core {

using Vec3 = Eigen::Vector3d;

enum class Role : std::uint8_t { kFollower = 0, kLeader = 1 };

/// What a vehicle knows of itself or of another vehicle at one instant.
/// last_input_mps2 is the acceleration the vehicle applied last step (u_last); it travels in the
/// state sample so a neighbour's candidate set can be predicted exactly as the neighbour does.
struct VehicleState {
  int id = 0;
  Role role = Role::kFollower;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
  Vec3 last_input_mps2 = Vec3::Zero();
};

/// A refused parameter: which field, and why, in words fit for a user.
struct ParamError {
  std::string field;
  std::string message;
};

}  // namespace flock::core
