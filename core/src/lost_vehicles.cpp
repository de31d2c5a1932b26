#include "flock/core/lost_vehicles.hpp"

namespace flock::core {

bool leader_counts_as_lost(ReportedFlight flight) { return flight != ReportedFlight::kNominal; }

bool known_on_ground(const OtherVehicle& other) {
  if (other.last_flight == ReportedFlight::kLanded) return true;
  return other.latest_pose_position_m && other.latest_pose_position_m->z() <= kLandedAltitude_m;
}

std::optional<VehicleState> clique_member(const OtherVehicle& other, bool planar) {
  if (other.state_fresh) return other.last_state;
  if (known_on_ground(other)) return std::nullopt;
  VehicleState obstacle = other.last_state;
  if (other.latest_pose_position_m) obstacle.position_m = *other.latest_pose_position_m;
  obstacle.velocity_mps.setZero();
  obstacle.last_input_mps2.setZero();
  if (planar) obstacle.position_m.z() = 0.0;
  return obstacle;
}

}  // namespace flock::core
