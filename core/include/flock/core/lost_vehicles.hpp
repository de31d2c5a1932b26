#pragma once
// What another vehicle is to the clique once its state stops, and when a leader counts as lost
// (issue 9, items 2 and 3). A vehicle whose state is lost is still an airframe in the air until it
// is known to be on the ground: it stays in the clique as a stationary obstacle (zero velocity
// and input, role follower even for a lost leader: it gives no velocity reference) at its latest
// known position, which is its latest pose when a pose source still
// publishes one, else the position of its last state. It is known to be on the ground when its
// last state reported LANDED, or when its latest pose is at most kLandedAltitude_m above the
// ground (z, ENU, metres). It enters a vehicle's clique only while it is within `obstacle_range_m`
// of that vehicle: the agent passes the desired distance d_t, inside which the pair potential only
// repels, so a hovering airframe pushes its neighbours away and never holds the flock back.
// Pure: no clock, no I/O; the caller says what is fresh.

#include "flock/core/types.hpp"

#include <optional>

namespace flock::core {

/// A pose at or below this height (m, ENU z) is an airframe on the ground: a landed Tello's
/// mocap markers sit a few centimetres up, a flying vehicle of any preset is far higher.
inline constexpr double kLandedAltitude_m = 0.15;

/// What a vehicle last reported of its flight, as far as its neighbours' safety rules need it.
enum class ReportedFlight : std::uint8_t {
  kNominal,        ///< waiting, flocking, or holding on an operator's command
  kHoldPoseLost,   ///< hovering blind: it lost its own pose
  kLanding,
  kLanded,
  kEmergency,      ///< motors off
};

/// A leader counts as lost for its followers unless it reports nominal flight: a leader that
/// hovers without its pose, lands, has landed or stopped its motors leads nowhere.
bool leader_counts_as_lost(ReportedFlight flight);

/// What an agent knows of another vehicle at one step.
struct OtherVehicle {
  VehicleState last_state;           ///< its last state (position, velocity, input, role)
  bool state_fresh = false;          ///< within the neighbour timeout and alive by liveliness
  ReportedFlight last_flight = ReportedFlight::kNominal;  ///< from its last state
  std::optional<Vec3> latest_pose_position_m;  ///< its latest pose from a pose source, if any
};

/// True when a vehicle is known to be on the ground (see the header comment).
bool known_on_ground(const OtherVehicle& other);

/// The vehicle as it enters the clique of the vehicle at `self_position_m`: its last state when
/// fresh (the caller predicts it), else a stationary obstacle at its latest known position while
/// that is within `obstacle_range_m`; nullopt once it is known to be on the ground or while it is
/// farther. `planar`: z of the obstacle set to 0 and distances taken in the plane (2-D runs).
std::optional<VehicleState> clique_member(const OtherVehicle& other, const Vec3& self_position_m,
                                          double obstacle_range_m, bool planar);

}  // namespace flock::core
