#pragma once
// Leader reference paths. A path maps time to a desired position and velocity; the leader node
// (or the experiment runner) tracks it. Paths start after a hold time during which the leader
// stays at its start point. Units: m, s, m/s.

#include "flock/core/types.hpp"

#include <expected>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace flock::core {

struct PathSample {
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_mps = Vec3::Zero();
};

class LeaderPath {
 public:
  virtual ~LeaderPath() = default;
  virtual PathSample at(double t_s) const = 0;
};

struct PathParams {
  std::string kind = "s-curve";  ///< s-curve | line | circle | waypoints
  Vec3 start_m = Vec3::Zero();
  double speed_mps = 0.2;
  double hold_s = 5.0;           ///< time at the start before moving
  double heading_rad = 0.0;      ///< line, s-curve: direction of travel from +x, CCW
  double s_leg_m = 4.0;          ///< s-curve: straight length before the first turn
  double s_radius_m = 1.5;       ///< s-curve: radius of each half-turn
  double circle_radius_m = 2.0;  ///< circle
  std::vector<Vec3> waypoints_m; ///< waypoints: visited in order at speed_mps, then hold
};

std::expected<std::unique_ptr<LeaderPath>, std::string> make_path(const PathParams& p);

/// Waypoint file: one "x y [z]" per line in metres; '#' starts a comment. Errors name the line.
std::expected<std::vector<Vec3>, std::string> parse_waypoints(std::string_view text);

}  // namespace flock::core
