#pragma once
// What decides a vehicle's velocity while it flies under its own control. A follower's guidance
// is core's flocking controller on k-NN + leader; the leader's guidance tracks its reference path.
// Guidance is pure computation on core types: no DDS, no clock (now_s is an argument).

#include <flock/common/config.hpp>
#include <flock/core/controller.hpp>
#include <flock/core/leader_path.hpp>

#include <expected>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace flock::agent {

struct GuidanceOutput {
  core::Vec3 velocity_cmd_mps = core::Vec3::Zero();
  core::Vec3 input_mps2 = core::Vec3::Zero();
  bool valid = true;
  std::vector<int> neighbour_ids;
};

class Guidance {
 public:
  virtual ~Guidance() = default;
  /// `others`: fresh states of the other vehicles (any order, leader included if known).
  /// `with_leader` false: hold, i.e. keep separation but do not travel with the leader.
  /// `passive_positions_m`: airframes that cannot get out of the way (lost, hovering blind, landing,
  /// motors off, waiting). The followers' controllers see them in `others`; the leader, which no
  /// potential steers, limits its closing speed toward them (core/separation_guard.hpp).
  virtual GuidanceOutput step(const core::VehicleState& self, std::span<const core::VehicleState> others,
                              std::span<const core::Vec3> passive_positions_m, bool with_leader, double now_s,
                              double dt_s) = 0;
  /// Flying under guidance resumed after a pause (HOLD, start).
  virtual void on_resume(const core::VehicleState& /*self*/, double /*now_s*/) {}
};

/// Follower: select_neighbours(k, sensing radius) then controller.step (MRF or Vásárhelyi).
std::expected<std::unique_ptr<Guidance>, std::string> make_follower_guidance(const config::Preset& preset,
                                                                             const std::string& controller);

/// Leader: v* = v_ref + gain·(p_ref − p), cut to v_max, its closing speed toward passive airframes
/// limited (stop at 2·r_coll + 0.1 m, τ = 1 s), where the reference is the preset's path,
/// run on its own clock that only advances while flying under guidance, and anchored at the
/// position where the leader first starts (a restarted leader continues from where it is).
std::expected<std::unique_ptr<Guidance>, std::string> make_leader_guidance(const config::Preset& preset,
                                                                           double position_gain_per_s = 1.0);

}  // namespace flock::agent
