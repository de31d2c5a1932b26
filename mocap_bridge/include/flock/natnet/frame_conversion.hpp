#pragma once
// Conversion from Motive's streaming frame to the swarm's ENU frame (x east, y north, z up),
// right-handed, metres. Motive streams Y-up by default and Z-up on request.
//
//   Y-up: (x, y, z)_motive -> (x, -z, y)_enu, a +90° rotation about x. Motive's +x stays +x
//         (east), Motive's -z becomes north, Motive's +y (up) becomes up.
//   Z-up: Motive's frame is taken as ENU unchanged.
//
// A quaternion (x, y, z, w) maps by rotating its vector part the same way, w unchanged: this is
// q_enu = r ⊗ q ⊗ r⁻¹, so a rigid body created in Motive with the identity orientation (its axes
// on Motive's axes) is the identity in ENU too. Its heading (yaw, CCW about +z from +x) is 0 when
// the drone's nose points along Motive's +x.

#include "flock/natnet/messages.hpp"

#include <expected>
#include <string>
#include <string_view>

namespace flock::natnet {

enum class UpAxis { y, z };

struct Vec3d {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

struct Quatd {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
};

/// "y" or "z" (also "Y"/"Z").
[[nodiscard]] std::expected<UpAxis, std::string> parse_up_axis(std::string_view text);

[[nodiscard]] Vec3d position_to_enu(Vec3f position_m, UpAxis up);
/// Converted and normalised; a zero or non-finite quaternion comes back unchanged (callers
/// check is_valid_orientation first).
[[nodiscard]] Quatd orientation_to_enu(Quatf orientation, UpAxis up);
[[nodiscard]] bool is_valid_orientation(Quatf orientation);

/// Heading of an ENU orientation: rotation about +z from +x, counter-clockwise, in (-π, π].
[[nodiscard]] double yaw_enu_rad(Quatd orientation_enu);

}  // namespace flock::natnet
