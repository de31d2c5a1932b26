#pragma once
// Guidance: what decides a vehicle's velocity while it flies under its own control, the one code
// path of the flight logic shared by flock-agent, flock-leader and flock-experiment's runner.
//  - a follower's guidance is a flocking controller (make_controller) on select_neighbours
//    (k nearest within the sensing radius, plus the leader);
//  - the leader's guidance tracks its reference path (track_leader_path): v* = v_ref + gain·(p_ref − p),
//    cut to v_max, its closing speed limited by a SeparationGuard toward passive airframes and,
//    relative to their motion, toward the other vehicles (no potential steers the leader). The path
//    runs on its own clock, which advances only while flying under guidance, and is anchored (in the
//    horizontal plane) at the position where the leader first starts, so a restarted leader
//    continues from where it is.
// A hold that keeps separation (the failsafe's HOLD) is guidance too: a follower flocks around the
// leader made stationary where it is (v_l = 0); the leader has none (it hovers in place).
// predict_neighbour brings a neighbour's state to the instant of the vehicle's own pose.
// Pure computation on core types: no DDS, no clock (now_s is an argument), no logging.

#include "flock/core/controller.hpp"
#include "flock/core/leader_path.hpp"
#include "flock/core/separation_guard.hpp"
#include "flock/core/types.hpp"

#include <expected>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace flock::core {

struct GuidanceOutput {
  Vec3 velocity_cmd_mps = Vec3::Zero();
  Vec3 input_mps2 = Vec3::Zero();
  bool valid = true;               ///< false: the controller refused its inputs (hover this step)
  bool braking = false;            ///< the controller's braking fallback chose the input
  std::vector<int> neighbour_ids;  ///< the clique: followers, then the leader if it is in
};

class Guidance {
 public:
  virtual ~Guidance() = default;
  /// `others`: fresh states of the other vehicles (any order, leader included if known; an entry
  /// with the vehicle's own id is skipped, so a caller may pass every vehicle).
  /// `passive_positions_m`: airframes that cannot get out of the way (lost, hovering blind, landing,
  /// motors off, waiting). The followers' controllers see them in `others`; the leader, which no
  /// potential steers, limits its closing speed toward them (separation_guard.hpp).
  virtual GuidanceOutput step(const VehicleState& self, std::span<const VehicleState> others,
                              std::span<const Vec3> passive_positions_m, double now_s, double dt_s) = 0;
  /// HOLD keeping separation. `last_known_leader`: the leader's latest state if it is not in
  /// `others` (lost: its airframe is still there). A follower flocks around the leader made
  /// stationary (velocity and input zero); a leader in `others` by id but with role follower (a lost
  /// leader entered as an obstacle) becomes that stationary leader. nullopt: no guided hold (the
  /// leader hovers in place).
  virtual std::optional<GuidanceOutput> hold(const VehicleState& /*self*/, std::span<const VehicleState> /*others*/,
                                             const std::optional<VehicleState>& /*last_known_leader*/,
                                             double /*now_s*/, double /*dt_s*/) {
    return std::nullopt;
  }
  /// Flying under guidance resumed after a pause (HOLD, start).
  virtual void on_resume(const VehicleState& /*self*/, double /*now_s*/) {}
  /// The role this guidance flies (a follower or the leader).
  virtual Role role() const = 0;
};

/// A neighbour's state `lag_s` after it was taken (its stamp is older than the own pose's by the
/// phase between the two vehicles' steps): it flies v + u·t after its state (its command is
/// v* = v + u*·Δt), so p + v·t + u·t²/2 and v + u·min(t, Δt). The same prediction as
/// candidates.hpp's, over the lag. A negative lag is taken as 0.
VehicleState predict_neighbour(const VehicleState& neighbour, double lag_s, double dt_s);

struct FollowerGuidanceParams {
  int k_neighbours = 2;
  double sensing_radius_m = 0.0;  ///< 0: unlimited
  bool leader_within_k = false;   ///< the leader takes one of the k slots (neighbours.hpp)
};

/// Follower: select_neighbours then controller->step. Throws std::invalid_argument on a null controller.
std::unique_ptr<Guidance> make_follower_guidance(std::unique_ptr<Controller> controller,
                                                 const FollowerGuidanceParams& params);

struct LeaderGuidanceParams {
  double position_gain_per_s = 1.0;  ///< pull toward the reference position
  double max_speed_mps = 1.0;        ///< v_max of the command
  double command_lead_s = 0.0;       ///< the swarm's command lead (0: the control period)
  SeparationGuard guard;             ///< toward passive airframes
};

/// Leader on `path` (make_path); an error names a bad parameter.
std::expected<std::unique_ptr<Guidance>, std::string> make_leader_guidance(const PathParams& path,
                                                                           const LeaderGuidanceParams& params);

}  // namespace flock::core
