#pragma once
// Leader reference paths. A path maps time to a desired position and velocity; the leader node
// (or the experiment runner) tracks it. Paths start after a hold time during which the leader
// stays at its start point. Units: m, s, m/s.

#include "flock/core/separation_guard.hpp"
#include "flock/core/types.hpp"

#include <expected>
#include <memory>
#include <string>
#include <span>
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

/// The leader's tracking law, shared by flock-experiment and flock-leader: feed-forward of the
/// reference velocity plus a proportional pull to the reference position, cut to v_max.
struct LeaderCommand {
  Vec3 velocity_cmd_mps = Vec3::Zero();
  /// The input the leader reports in its state samples, from which the followers predict it:
  /// the swarm's command law v* = v + u·lead inverted, u = (v* − v)/lead, where lead is the MRF
  /// command lead (Δt when that is 0, the paper's law). With a 0.35 s lead, dividing by Δt
  /// instead reported a lagging leader's one-step jump as up to 2 m/s², which a 1 s horizon
  /// turned into a predicted lunge of a metre toward the followers ahead of it.
  Vec3 input_mps2 = Vec3::Zero();
};
/// `passive_positions_m`: airframes that cannot get out of the way (lost, hovering blind, landing,
/// motors off, waiting); `moving`: the other vehicles as they fly. The command's closing speed
/// toward each is limited by `guard` (separation_guard.hpp; toward a moving one relative to its
/// motion) before the reported input is derived from it, so followers predict the leader as it
/// really flies. Both empty: no effect.
LeaderCommand track_leader_path(const PathSample& ref, const Vec3& position_m, const Vec3& velocity_mps,
                                double gain_per_s, double max_speed_mps, double lead_s,
                                std::span<const Vec3> passive_positions_m = {}, const SeparationGuard& guard = {},
                                std::span<const Airframe> moving = {});

/// Waypoint file: one "x y [z]" per line in metres; '#' starts a comment. Errors name the line.
std::expected<std::vector<Vec3>, std::string> parse_waypoints(std::string_view text);

}  // namespace flock::core
