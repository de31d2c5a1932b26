// Lost vehicles stay obstacles until known on the ground; which leader modes count as lost
// (issue 9, items 2 and 3). Hand-built cases.
#include "flock/core/lost_vehicles.hpp"

#include <gtest/gtest.h>

namespace flock::core {
namespace {

const Vec3 kSelf(1, 1.5, 1);    // within 1.2 m of every obstacle below
constexpr double kRange = 1.2;

OtherVehicle flying(int id, Vec3 p, Vec3 v, Vec3 u) {
  OtherVehicle o;
  o.last_state.id = id;
  o.last_state.position_m = p;
  o.last_state.velocity_mps = v;
  o.last_state.last_input_mps2 = u;
  return o;
}

TEST(LostVehicles, FreshStateEntersAsItIs) {
  OtherVehicle sut = flying(4, {1, 2, 1}, {0.3, 0, 0}, {0.1, 0, 0});
  sut.state_fresh = true;
  const auto m = clique_member(sut, kSelf, kRange, false);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->id, 4);
  EXPECT_EQ(m->position_m, Vec3(1, 2, 1));
  EXPECT_EQ(m->velocity_mps, Vec3(0.3, 0, 0));
  EXPECT_EQ(m->last_input_mps2, Vec3(0.1, 0, 0));
}

TEST(LostVehicles, LostWithoutPoseIsAStationaryObstacleAtItsLastState) {
  const OtherVehicle sut = flying(4, {1, 2, 1}, {0.3, 0.2, 0}, {0.1, 0, 0});
  const auto m = clique_member(sut, kSelf, kRange, false);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->id, 4);
  EXPECT_EQ(m->position_m, Vec3(1, 2, 1));
  EXPECT_EQ(m->velocity_mps, Vec3::Zero());
  EXPECT_EQ(m->last_input_mps2, Vec3::Zero());
}

TEST(LostVehicles, LostLeaderIsAnObstacleNotALeader) {
  OtherVehicle sut = flying(1, {1, 2, 1}, {0.2, 0, 0}, {});
  sut.last_state.role = Role::kLeader;
  const auto m = clique_member(sut, kSelf, kRange, false);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->id, 1);
  EXPECT_EQ(m->role, Role::kFollower);
}

TEST(LostVehicles, LostWithPoseFollowsThePose) {
  OtherVehicle sut = flying(4, {1, 2, 1}, {0.3, 0, 0}, {});
  sut.latest_pose_position_m = Vec3(1.5, 2, 0.6);  // descending, still airborne
  const auto m = clique_member(sut, kSelf, kRange, false);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->position_m, Vec3(1.5, 2, 0.6));
  EXPECT_EQ(m->velocity_mps, Vec3::Zero());
}

TEST(LostVehicles, PlanarObstacleHasZeroHeight) {
  OtherVehicle sut = flying(4, {1, 2, 1}, {}, {});
  sut.latest_pose_position_m = Vec3(1.5, 2, 0.6);
  const auto m = clique_member(sut, kSelf, kRange, true);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->position_m, Vec3(1.5, 2, 0));
}

TEST(LostVehicles, PoseOnTheGroundRemovesIt) {
  OtherVehicle sut = flying(4, {1, 2, 1}, {}, {});
  sut.latest_pose_position_m = Vec3(1.5, 2, 0.15);
  EXPECT_TRUE(known_on_ground(sut));
  EXPECT_FALSE(clique_member(sut, kSelf, kRange, false));
  sut.latest_pose_position_m = Vec3(1.5, 2, 0.16);
  EXPECT_FALSE(known_on_ground(sut));
  EXPECT_TRUE(clique_member(sut, kSelf, kRange, false));
}

TEST(LostVehicles, LastStateLandedRemovesIt) {
  OtherVehicle sut = flying(4, {1, 2, 0.05}, {}, {});
  sut.last_flight = ReportedFlight::kLanded;
  EXPECT_FALSE(clique_member(sut, kSelf, kRange, false));
}

TEST(LostVehicles, LandingOrEmergencyWithoutPoseStaysAnObstacle) {
  for (auto f : {ReportedFlight::kLanding, ReportedFlight::kEmergency, ReportedFlight::kHoldPoseLost}) {
    OtherVehicle sut = flying(4, {1, 2, 1}, {}, {});
    sut.last_flight = f;
    EXPECT_TRUE(clique_member(sut, kSelf, kRange, false)) << static_cast<int>(f);
  }
}

TEST(LostVehicles, FreshStateOfALandedVehicleStillEnters) {
  // A vehicle still publishing is the neighbour it reports to be; only lost ones are judged here.
  OtherVehicle sut = flying(4, {1, 2, 0}, {}, {});
  sut.state_fresh = true;
  sut.last_flight = ReportedFlight::kLanded;
  EXPECT_TRUE(clique_member(sut, kSelf, kRange, false));
}

TEST(LostVehicles, ObstacleBeyondTheRangeStaysOut) {
  // Obstacle at (1, 2, 1), self at (1, 0, 1): 2 m apart. In the plane, self at (1, 0, 5): 2 m too.
  const OtherVehicle sut = flying(4, {1, 2, 1}, {}, {});
  EXPECT_FALSE(clique_member(sut, Vec3(1, 0, 1), 1.99, false));
  EXPECT_TRUE(clique_member(sut, Vec3(1, 0, 1), 2.01, false));
  EXPECT_FALSE(clique_member(sut, Vec3(1, 0, 5), 1.99, true));
  EXPECT_TRUE(clique_member(sut, Vec3(1, 0, 5), 2.01, true));
  EXPECT_FALSE(clique_member(sut, Vec3(1, 0, 5), 2.01, false));  // 3-D: sqrt(4 + 16) m away
}

TEST(LostVehicles, FreshStateEntersAtAnyDistance) {
  OtherVehicle sut = flying(4, {10, 0, 1}, {}, {});
  sut.state_fresh = true;
  EXPECT_TRUE(clique_member(sut, Vec3::Zero(), 0.5, false));
}

TEST(LeaderLost, OnlyNominalFlightLeads) {
  EXPECT_FALSE(leader_counts_as_lost(ReportedFlight::kNominal));
  EXPECT_TRUE(leader_counts_as_lost(ReportedFlight::kHoldPoseLost));
  EXPECT_TRUE(leader_counts_as_lost(ReportedFlight::kLanding));
  EXPECT_TRUE(leader_counts_as_lost(ReportedFlight::kLanded));
  EXPECT_TRUE(leader_counts_as_lost(ReportedFlight::kEmergency));
}

}  // namespace
}  // namespace flock::core
