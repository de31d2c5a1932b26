#include "flock/core/lost_vehicles.hpp"

namespace flock::core {

bool leader_counts_as_lost(ReportedFlight flight) { return flight != ReportedFlight::kNominal; }

bool known_on_ground(const OtherVehicle& other) {
  if (other.last_flight == ReportedFlight::kLanded) return true;
  return other.latest_pose_position_m && other.latest_pose_position_m->z() <= kLandedAltitude_m;
}

std::optional<VehicleState> clique_member(const OtherVehicle& other, const Vec3& self_position_m,
                                          double obstacle_range_m, bool planar) {
  if (other.state_fresh) return other.last_state;
  if (known_on_ground(other)) return std::nullopt;
  VehicleState obstacle = other.last_state;
  if (other.latest_pose_position_m) obstacle.position_m = *other.latest_pose_position_m;
  obstacle.role = Role::kFollower;  // an obstacle leads nowhere: no velocity reference
  obstacle.velocity_mps.setZero();
  obstacle.last_input_mps2.setZero();
  Vec3 self = self_position_m;
  if (planar) {
    obstacle.position_m.z() = 0.0;
    self.z() = 0.0;
  }
  if ((obstacle.position_m - self).norm() > obstacle_range_m) return std::nullopt;
  return obstacle;
}

}  // namespace flock::core
