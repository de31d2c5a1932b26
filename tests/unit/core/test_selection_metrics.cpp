// Neighbour selection, metrics, the Vásárhelyi baseline and its braking curve: hand-built cases.
#include "flock/core/metrics.hpp"
#include "flock/core/neighbours.hpp"
#include "flock/core/vasarhelyi.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flock::core {
namespace {

VehicleState at(int id, double x, double y, Role role = Role::kFollower, Vec3 v = Vec3::Zero()) {
  VehicleState s;
  s.id = id;
  s.role = role;
  s.position_m = Vec3(x, y, 0);
  s.velocity_mps = v;
  return s;
}

TEST(Neighbours, KNearestFollowersPlusTheLeader) {
  // Self id 2 at the origin; followers at 1, 2, 0.5, 3 m; leader far away at 10 m.
  const std::vector<VehicleState> all{at(1, 10, 0, Role::kLeader), at(2, 0, 0), at(3, 1, 0),
                                      at(4, 0, 2), at(5, -0.5, 0), at(6, 3, 0)};
  const auto sut = select_neighbours(all[1], all, 3);
  ASSERT_EQ(sut.followers.size(), 3u);
  EXPECT_EQ(sut.followers[0].id, 5);
  EXPECT_EQ(sut.followers[1].id, 3);
  EXPECT_EQ(sut.followers[2].id, 4);
  EXPECT_TRUE(sut.has_leader);
  EXPECT_EQ(sut.leader.id, 1);
}

TEST(Neighbours, LeaderWithinKTakesOneOfTheKPlaces) {
  // The same flock, the paper's reading: at most k = 3 neighbours, the leader among them, so
  // only the two nearest followers (5 at 0.5 m, 3 at 1 m) join it. With no leader in sight
  // the k places all go to followers.
  const std::vector<VehicleState> all{at(1, 10, 0, Role::kLeader), at(2, 0, 0), at(3, 1, 0),
                                      at(4, 0, 2), at(5, -0.5, 0), at(6, 3, 0)};
  const auto sut = select_neighbours(all[1], all, 3, std::numeric_limits<double>::infinity(), true);
  ASSERT_EQ(sut.followers.size(), 2u);
  EXPECT_EQ(sut.followers[0].id, 5);
  EXPECT_EQ(sut.followers[1].id, 3);
  EXPECT_TRUE(sut.has_leader);
  const std::vector<VehicleState> no_leader(all.begin() + 1, all.end());
  EXPECT_EQ(select_neighbours(all[1], no_leader, 3, std::numeric_limits<double>::infinity(), true).followers.size(), 3u);
}

TEST(Neighbours, TiesGoToTheLowerIdAndRadiusCaps) {
  const std::vector<VehicleState> all{at(2, 0, 0), at(7, 1, 0), at(3, -1, 0), at(4, 0, 5)};
  const auto tie = select_neighbours(all[0], all, 1);
  ASSERT_EQ(tie.followers.size(), 1u);
  EXPECT_EQ(tie.followers[0].id, 3);
  const auto capped = select_neighbours(all[0], all, 3, 2.0);
  EXPECT_EQ(capped.followers.size(), 2u);  // id 4 at 5 m is outside the 2 m radius
  EXPECT_FALSE(capped.has_leader);
}

TEST(Neighbours, FewerOthersThanKGivesAll) {
  const std::vector<VehicleState> all{at(2, 0, 0), at(3, 1, 0)};
  EXPECT_EQ(select_neighbours(all[0], all, 3).followers.size(), 1u);
}

TEST(Metrics, SmallCaseByHand) {
  // Leader 1 at (0,0) v (1,0); 2 at (1,0) v (0,1); 3 at (0,2) v (1,0).
  // order: vehicle 2: cos∠(v2,v3) = 0, cos∠(v2,v1) = 0 → 0; vehicle 3: cos∠(v3,v2) = 0,
  // cos∠(v3,v1) = 1 → 0.5; the leader has no neighbours. order = (0 + 0.5)/2 = 0.25.
  // nearest: 1 → 1 m, 2 → 1 m, 3 → 2 m: d_min 1, d_avg 4/3, d_max 2.
  const std::vector<VehicleState> v{at(1, 0, 0, Role::kLeader, Vec3(1, 0, 0)), at(2, 1, 0, Role::kFollower, Vec3(0, 1, 0)),
                                    at(3, 0, 2, Role::kFollower, Vec3(1, 0, 0))};
  const std::vector<std::vector<int>> nb{{}, {3, 1}, {2, 1}};
  const auto sut = compute_instant_metrics(v, nb, 0.12);
  EXPECT_NEAR(sut.order, 0.25, 1e-12);
  EXPECT_NEAR(sut.d_min_m, 1.0, 1e-12);
  EXPECT_NEAR(sut.d_avg_m, 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(sut.d_max_m, 2.0, 1e-12);
  EXPECT_FALSE(sut.unsafe);
  EXPECT_TRUE(compute_instant_metrics(v, nb, 0.6).unsafe);  // 2·0.6 = 1.2 m > 1 m
}

TEST(Metrics, OrderOfAlignedFlockIsOne) {
  const Vec3 v(0.2, 0.1, 0);
  const std::vector<Vec3> nb{v, 2 * v};
  EXPECT_NEAR(order_of(v, nb), 1.0, 1e-12);
  const std::vector<Vec3> opposite{-v};
  EXPECT_NEAR(order_of(v, opposite), -1.0, 1e-12);
}

TEST(Vasarhelyi, BrakingCurveHandValues) {
  // a = 1, p = 2: the linear part holds while r·p < a/p = 0.5.
  EXPECT_DOUBLE_EQ(braking_curve(-1.0, 1.0, 2.0), 0.0);
  EXPECT_NEAR(braking_curve(0.1, 1.0, 2.0), 0.2, 1e-12);
  EXPECT_NEAR(braking_curve(1.0, 1.0, 2.0), std::sqrt(1.75), 1e-12);  // sqrt(2·1·1 − 1/4)
  EXPECT_NEAR(braking_curve(0.25, 1.0, 2.0), 0.5, 1e-12);              // continuous at the joint
}

VasarhelyiParams plain() {
  VasarhelyiParams p;
  p.flock_speed_mps = 0.2;
  p.max_speed_mps = 0.35;
  p.repulsion_range_m = 0.5;
  p.repulsion_gain_per_s = 1.0;
  p.friction_range_m = 0.6;
  p.friction_gain = 0.5;
  p.friction_slack_mps = 0.05;
  p.friction_slope_per_s = 2.0;
  p.friction_accel_mps2 = 0.5;
  p.cohesion_range_m = 0.6;
  p.cohesion_gain_per_s = 0.0;
  return p;
}

TEST(Vasarhelyi, RepulsionPushesAway) {
  // neighbour 0.3 m along +x: p_rep·(r0 − d)·(p_i − p_j)/d = 1·0.2·(−1, 0)
  const auto sut = VasarhelyiController::create(plain()).value();
  const std::vector<VehicleState> nb{at(3, 0.3, 0)};
  const auto out = sut.step(at(2, 0, 0), nb, std::nullopt, 0.05);
  EXPECT_NEAR(out.velocity_cmd_mps.x(), -0.2, 1e-12);
  EXPECT_NEAR(out.velocity_cmd_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(out.input_mps2.x(), -4.0, 1e-12);  // (v* − v)/dt
}

TEST(Vasarhelyi, FrictionAlignsTowardTheNeighbourVelocity) {
  // d = 1 m, r = d − r0_frict = 0.4 → r·p = 0.8 ≥ a/p = 0.25 → D = sqrt(2·0.5·0.4 − 0.0625)
  // = 0.5809 m/s. v_j − v_i = (0.8, 0): vd = 0.8 > D → C·(0.8 − 0.5809) = 0.5·0.2191 along +x.
  const auto sut = VasarhelyiController::create(plain()).value();
  const std::vector<VehicleState> nb{at(3, 0, 1, Role::kFollower, Vec3(0.8, 0, 0))};
  const auto out = sut.step(at(2, 0, 0), nb, std::nullopt, 0.05);
  EXPECT_NEAR(out.velocity_cmd_mps.x(), 0.5 * (0.8 - std::sqrt(0.4 - 0.0625)), 1e-12);
}

TEST(Vasarhelyi, SelfPropulsionAndSpeedCut) {
  auto p = plain();
  p.flock_speed_mps = 1.0;  // above v_max 0.35: the output is cut
  const auto sut = VasarhelyiController::create(p).value();
  const auto out = sut.step(at(2, 0, 0, Role::kFollower, Vec3(0, 0.1, 0)), {}, std::nullopt, 0.05);
  EXPECT_NEAR(out.velocity_cmd_mps.y(), 0.35, 1e-12);
  p.friction_accel_mps2 = -1;
  EXPECT_EQ(VasarhelyiController::create(p).error().field, "friction_accel_mps2");
}

TEST(Vasarhelyi, CohesionPullsFromBeyondItsRange) {
  auto p = plain();
  p.cohesion_gain_per_s = 0.5;
  p.friction_gain = 0.0;
  const auto sut = VasarhelyiController::create(p).value();
  const std::vector<VehicleState> nb{at(3, 0, 1.6)};
  const auto out = sut.step(at(2, 0, 0), nb, std::nullopt, 0.05);
  EXPECT_NEAR(out.velocity_cmd_mps.y(), 0.35, 1e-12);  // 0.5·(1.6 − 0.6) = 0.5 → cut to 0.35
}

}  // namespace
}  // namespace flock::core

#include "flock/core/olfati_saber.hpp"

namespace flock::core {
namespace {

TEST(OlfatiSaber, SigmaNormAndBumpHandValues) {
  EXPECT_NEAR(sigma_norm(Vec3(1, 0, 0), 0.1), (std::sqrt(1.1) - 1.0) / 0.1, 1e-12);  // 0.488088
  EXPECT_DOUBLE_EQ(bump(0.1, 0.2), 1.0);
  EXPECT_NEAR(bump(0.6, 0.2), 0.5, 1e-12);  // ½(1 + cos(π·0.4/0.8))
  EXPECT_DOUBLE_EQ(bump(1.5, 0.2), 0.0);
}

TEST(OlfatiSaber, NavigationalFeedbackPullsTowardTheLeader) {
  // Leader 10 m ahead at rest, far beyond the α range: u = −c1·(q_i − q_r) = 0.1·10 = 1 m/s²
  // along +x; v* = 0 + 1·0.05 = 0.05 m/s.
  OlfatiSaberParams p;
  p.leader_position_gain = 0.1;
  const auto sut = OlfatiSaberController::create(p).value();
  VehicleState leader = at(1, 10, 0, Role::kLeader);
  const auto out = sut.step(at(2, 0, 0), {}, leader, 0.05);
  EXPECT_NEAR(out.velocity_cmd_mps.x(), 0.05, 1e-12);
  EXPECT_NEAR(out.input_mps2.x(), 1.0, 1e-12);
  p.phi_b = 1.0;  // below phi_a = 5
  EXPECT_EQ(OlfatiSaberController::create(p).error().field, "phi_b");
}

TEST(OlfatiSaber, GradientRepelsInsideTheDesiredDistance) {
  OlfatiSaberParams p;
  p.consensus_gain = 0.0;
  const auto sut = OlfatiSaberController::create(p).value();
  const std::vector<VehicleState> nb{at(3, 0.3, 0)};  // closer than d = 0.5165 m
  EXPECT_LT(sut.step(at(2, 0, 0), nb, std::nullopt, 0.05).velocity_cmd_mps.x(), 0.0);
}

}  // namespace
}  // namespace flock::core
