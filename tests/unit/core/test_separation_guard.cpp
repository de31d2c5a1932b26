// The closing-speed limit toward passive and moving airframes (core/separation_guard.hpp). Expected
// values are worked out by hand from v·n ≤ v_j·n + max(0, d − d_stop)/τ with d_stop = 0.34 m,
// τ = 1 s (v_j = 0 for a passive airframe).
#include "flock/core/leader_path.hpp"
#include "flock/core/separation_guard.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace flock::core {
namespace {

constexpr SeparationGuard kGuard{0.34, 1.0};

Vec3 guarded(const Vec3& v, std::vector<Vec3> passive) {
  return limit_closing_speed(Vec3::Zero(), v, passive, kGuard);
}

TEST(SeparationGuard, SlowsTheApproachToTheGapBeyondTheStopDistanceOverTau) {
  // d = 0.5 m: allowed closing speed (0.5 − 0.34)/1 = 0.16 m/s.
  const Vec3 v = guarded({0.2, 0.0, 0.0}, {{0.5, 0.0, 0.0}});
  EXPECT_NEAR(v.x(), 0.16, 1e-12);
  EXPECT_NEAR(v.y(), 0.0, 1e-12);
}

TEST(SeparationGuard, InsideTheStopDistanceOnlyTheClosingComponentIsRemoved) {
  // d = 0.3 m < d_stop: no closing at all; the 0.1 m/s across is kept.
  const Vec3 v = guarded({0.2, 0.1, 0.0}, {{0.3, 0.0, 0.0}});
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 0.1, 1e-12);
}

TEST(SeparationGuard, MovingAwayOrFarAwayIsUntouched) {
  EXPECT_TRUE(guarded({-0.2, 0.0, 0.0}, {{0.3, 0.0, 0.0}}).isApprox(Vec3(-0.2, 0.0, 0.0)));
  // d = 2 m: allowed 1.66 m/s, far above 0.2 m/s.
  EXPECT_TRUE(guarded({0.2, 0.0, 0.0}, {{2.0, 0.0, 0.0}}).isApprox(Vec3(0.2, 0.0, 0.0)));
}

TEST(SeparationGuard, AVehicleFlyingWithUsCostsNothing) {
  // A follower 0.3 m ahead (inside d_stop) flying the same 0.2 m/s: allowed 0.2 + 0 = 0.2 m/s.
  const std::vector<Airframe> ahead{{{0.3, 0.0, 0.0}, {0.2, 0.0, 0.0}}};
  EXPECT_TRUE(limit_closing_speed(Vec3::Zero(), Vec3(0.2, 0.0, 0.0), ahead, kGuard).isApprox(Vec3(0.2, 0.0, 0.0)));
}

TEST(SeparationGuard, ASlowerVehicleAheadIsClosedInOnOnlyByTheGapOverTau) {
  // 0.5 m ahead at 0.05 m/s: allowed 0.05 + (0.5 − 0.34)/1 = 0.21 m/s, so 0.3 m/s becomes 0.21.
  const std::vector<Airframe> ahead{{{0.5, 0.0, 0.0}, {0.05, 0.0, 0.0}}};
  EXPECT_NEAR(limit_closing_speed(Vec3::Zero(), Vec3(0.3, 0.0, 0.0), ahead, kGuard).x(), 0.21, 1e-12);
}

TEST(SeparationGuard, AVehicleComingAtUsInsideTheStopDistanceIsBackedAwayFrom) {
  // 0.3 m ahead coming back at 0.1 m/s: allowed −0.1 + 0 = −0.1 m/s, i.e. back off at 0.1 m/s.
  const std::vector<Airframe> ahead{{{0.3, 0.0, 0.0}, {-0.1, 0.0, 0.0}}};
  EXPECT_NEAR(limit_closing_speed(Vec3::Zero(), Vec3(0.2, 0.0, 0.0), ahead, kGuard).x(), -0.1, 1e-12);
}

TEST(SeparationGuard, DiagonalObstacleRemovesOnlyTheExcessAlongItsDirection) {
  // p_j = (0.3, 0.3): d = 0.424264 m, n = (0.707107, 0.707107), allowed 0.084264 m/s.
  // v = (0.2, 0): closing 0.141421, excess 0.057157, v − 0.057157·n = (0.159584, −0.040416).
  const Vec3 v = guarded({0.2, 0.0, 0.0}, {{0.3, 0.3, 0.0}});
  EXPECT_NEAR(v.x(), 0.159584, 1e-6);
  EXPECT_NEAR(v.y(), -0.040416, 1e-6);
}

TEST(SeparationGuard, NonFiniteOrCoincidentAirframesAreSkipped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(guarded({0.2, 0.0, 0.0}, {{nan, 0.0, 0.0}, {0.0, 0.0, 0.0}}).isApprox(Vec3(0.2, 0.0, 0.0)));
}

TEST(SeparationGuard, AVehicleFlyingAtAHoveringAirframeStopsShortOfIt) {
  // A first-order vehicle (lag 0.35 s, the Tello model's) commanded 0.2 m/s straight at an airframe
  // 1 m ahead, the guard applied every 50 ms: it must never come inside 2·r_coll = 0.24 m, and it
  // must settle near d_stop (the closing speed is (d − d_stop)/τ, a first-order approach).
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  const std::vector<Vec3> passive{{1.0, 0.0, 0.0}};
  double closest_m = 1.0;
  for (int step = 0; step < 400; ++step) {
    const Vec3 cmd = limit_closing_speed(p, {0.2, 0.0, 0.0}, passive, kGuard);
    v += (cmd - v) * (0.05 / 0.35);
    p += v * 0.05;
    closest_m = std::min(closest_m, (passive[0] - p).norm());
  }
  EXPECT_GT(closest_m, 0.24);
  EXPECT_NEAR((passive[0] - p).norm(), 0.34, 0.02);
}

}  // namespace
}  // namespace flock::core

namespace flock::core {
namespace {

TEST(SeparationGuard, TheLeaderReportsTheInputOfItsGuardedCommand) {
  // On its path (no position error) at 0.2 m/s along x, an airframe hovering blind 0.5 m ahead:
  // the command is limited to (0.5 − 0.34)/1 = 0.16 m/s, and the reported input is the command law
  // inverted on that command, (0.16 − 0.2)/0.35 = −0.1142857 m/s².
  const PathSample ref{Vec3::Zero(), Vec3(0.2, 0.0, 0.0)};
  const std::vector<Vec3> passive{{0.5, 0.0, 0.0}};
  const auto c = track_leader_path(ref, Vec3::Zero(), Vec3(0.2, 0.0, 0.0), 1.0, 0.35, 0.35, passive, kGuard);
  EXPECT_NEAR(c.velocity_cmd_mps.x(), 0.16, 1e-12);
  EXPECT_NEAR(c.input_mps2.x(), -0.1142857, 1e-6);
  // Without passive airframes the command is the path's.
  const auto free = track_leader_path(ref, Vec3::Zero(), Vec3(0.2, 0.0, 0.0), 1.0, 0.35, 0.35);
  EXPECT_NEAR(free.velocity_cmd_mps.x(), 0.2, 1e-12);
}

}  // namespace
}  // namespace flock::core
