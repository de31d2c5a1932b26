// The leader's guidance near an airframe that cannot get out of the way (core/guidance.hpp, built from a preset by common/flight_setup.hpp).
// Expected values: the issue ("a killed vehicle's airframe gets flown into" must not happen; the
// safety distance is 2·r_coll) and hand computation of the closing-speed limit.
#include "flock/common/flight_setup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

namespace flock::core {
namespace {

config::Preset line_preset() {
  auto preset = config::load_preset("paper-tuned");
  EXPECT_TRUE(preset.has_value());
  config::Preset p = *preset;
  p.scenario.path.kind = "line";
  p.scenario.path.hold_s = 0.0;
  return p;
}

/// Flies the leader on a first-order vehicle (the Tello model's 0.35 s lag) for 20 s at Δt with
/// one airframe hovering 1.5 m ahead on its line, passive or not; returns the closest approach.
double closest_approach_m(bool passive) {
  const config::Preset preset = line_preset();
  auto g = config::make_leader_guidance(preset);
  EXPECT_TRUE(g.has_value());
  core::VehicleState self;
  self.id = 1;
  self.role = core::Role::kLeader;
  const double dt_s = preset.mrf.period_s;
  (*g)->on_resume(self, 0.0);
  const double heading_rad = preset.scenario.path.heading_rad;
  const core::Vec3 airframe_m = 1.5 * core::Vec3(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const std::vector<core::Vec3> passive_m{airframe_m};
  double closest_m = 1e9;
  for (double t = dt_s; t < 20.0; t += dt_s) {
    const auto out = (*g)->step(self, {}, passive ? std::span<const core::Vec3>(passive_m)
                                                  : std::span<const core::Vec3>(), t, dt_s);
    self.velocity_mps += (out.velocity_cmd_mps - self.velocity_mps) * (dt_s / 0.35);
    self.position_m += self.velocity_mps * dt_s;
    self.last_input_mps2 = out.input_mps2;
    closest_m = std::min(closest_m, (airframe_m - self.position_m).norm());
  }
  return closest_m;
}

TEST(LeaderGuidance, StopsShortOfAPassiveAirframeOnItsPath) {
  const double safety_m = 2.0 * line_preset().mrf.collision_radius_m;
  EXPECT_GT(closest_approach_m(true), safety_m);
}

TEST(LeaderGuidance, WithoutThePassiveListItWouldFlyThroughIt) {
  // The same flight with the airframe not reported as passive: the path goes straight through it.
  // This is what the guard prevents, so the first test is not passing by accident.
  EXPECT_LT(closest_approach_m(false), 0.05);
}

TEST(PredictNeighbour, FliesItsStateForwardByTheLag) {
  // By hand: p = 1 + 0.5·0.1 + ½·1·0.1² = 1.055; v = 0.5 + 1·min(0.1, 0.05) = 0.55.
  core::VehicleState n;
  n.position_m = core::Vec3(1.0, 0.0, 0.0);
  n.velocity_mps = core::Vec3(0.5, 0.0, 0.0);
  n.last_input_mps2 = core::Vec3(1.0, 0.0, 0.0);
  const auto p = core::predict_neighbour(n, 0.1, 0.05);
  EXPECT_NEAR(p.position_m.x(), 1.055, 1e-12);
  EXPECT_NEAR(p.velocity_mps.x(), 0.55, 1e-12);
  const auto back = core::predict_neighbour(n, -0.2, 0.05);  // a negative lag moves nothing
  EXPECT_EQ(back.position_m, n.position_m);
  EXPECT_EQ(back.velocity_mps, n.velocity_mps);
}

/// A follower at the origin, closer than d_t (0.52 m in paper-tuned) to three follower neighbours
/// (k = 3, so all three are its k nearest) and to the leader 0.46 m ahead, which flies away at 0.3 m/s.
struct HoldScene {
  core::VehicleState self, other, other5, other6, leader;
  std::vector<core::VehicleState> followers() const { return {other, other5, other6}; }
  HoldScene() {
    self.id = 3;
    other.id = 4;
    other.position_m = core::Vec3(0.0, 0.40, 0.0);
    other5.id = 5;
    other5.position_m = core::Vec3(0.0, -0.42, 0.0);
    other6.id = 6;
    other6.position_m = core::Vec3(-0.44, 0.0, 0.0);
    leader.id = 1;
    leader.role = core::Role::kLeader;
    leader.position_m = core::Vec3(0.46, 0.0, 0.0);
    leader.velocity_mps = core::Vec3(0.3, 0.0, 0.0);
    leader.last_input_mps2 = core::Vec3(0.2, 0.0, 0.0);
  }
};

std::unique_ptr<core::Guidance> follower() {
  auto g = config::make_follower_guidance(line_preset(), "mrf");
  EXPECT_TRUE(g.has_value());
  return std::move(*g);
}

TEST(FollowerGuidance, HoldFlocksAroundTheLeaderMadeStationary) {
  // The failsafe's HOLD: v_l = 0 (algorithm.md: the leader is a stationary vehicle of the clique).
  const HoldScene s;
  core::VehicleState still = s.leader;
  still.velocity_mps.setZero();
  still.last_input_mps2.setZero();
  std::vector<core::VehicleState> moving = s.followers(), stationary = s.followers();
  moving.push_back(s.leader);
  stationary.push_back(still);
  const auto held = follower()->hold(s.self, moving, std::nullopt, 0.0, 0.05);
  const auto reference = follower()->step(s.self, stationary, {}, 0.0, 0.05);
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(held->velocity_cmd_mps, reference.velocity_cmd_mps);
  EXPECT_EQ(held->neighbour_ids, (std::vector<int>{4, 5, 6, 1}));
  // ...which differs from flocking with the leader moving (so the hold did zero it).
  const auto flocking = follower()->step(s.self, moving, {}, 0.0, 0.05);
  EXPECT_NE(flocking.velocity_cmd_mps, reference.velocity_cmd_mps);
}

TEST(FollowerGuidance, HoldKeepsALostLeaderInTheClique) {
  const HoldScene s;
  // Not in `others` at all: its last known state enters, stationary, as the leader.
  const std::vector<core::VehicleState> without = s.followers();
  const auto held = follower()->hold(s.self, without, s.leader, 0.0, 0.05);
  ASSERT_TRUE(held.has_value());
  EXPECT_EQ(held->neighbour_ids, (std::vector<int>{4, 5, 6, 1}));
  // In as an obstacle (role follower, stationary): it becomes the leader of the hold, beside the
  // three nearest followers (as a follower it would not be among the k = 3 nearest at all).
  core::VehicleState obstacle = s.leader;
  obstacle.role = core::Role::kFollower;
  obstacle.velocity_mps.setZero();
  obstacle.last_input_mps2.setZero();
  std::vector<core::VehicleState> with_obstacle = s.followers();
  with_obstacle.push_back(obstacle);
  const auto as_leader = follower()->hold(s.self, with_obstacle, s.leader, 0.0, 0.05);
  ASSERT_TRUE(as_leader.has_value());
  EXPECT_EQ(as_leader->neighbour_ids, (std::vector<int>{4, 5, 6, 1}));
}

TEST(LeaderGuidance, HasNoGuidedHold) {
  auto g = config::make_leader_guidance(line_preset());
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ((*g)->role(), core::Role::kLeader);
  EXPECT_FALSE((*g)->hold(core::VehicleState{}, {}, std::nullopt, 0.0, 0.05).has_value());
  EXPECT_EQ(follower()->role(), core::Role::kFollower);
}

}  // namespace
}  // namespace flock::core
