// Operator jog: clamped to the speed limit, never closing on a neighbour inside the keep-out
// distance. Expected values are hand-computed.
#include "flock/core/jog.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace flock::core {
namespace {

VehicleState at(double x, double y) {
  VehicleState s;
  s.position_m = Vec3(x, y, 0.0);
  return s;
}

TEST(Jog, ClampedToTheSpeedLimit) {
  const Vec3 v = jog_velocity(Vec3(3.0, 4.0, 0.0), at(0, 0), {}, 0.35, 0.5);
  EXPECT_NEAR(v.norm(), 0.35, 1e-12);
  EXPECT_NEAR(v.x(), 0.21, 1e-12);  // 0.35 * 3/5
  EXPECT_NEAR(v.y(), 0.28, 1e-12);  // 0.35 * 4/5
}

TEST(Jog, SlowRequestUnchanged) {
  const Vec3 v = jog_velocity(Vec3(0.1, 0.0, 0.0), at(0, 0), {}, 0.35, 0.5);
  EXPECT_EQ(v, Vec3(0.1, 0.0, 0.0));
}

TEST(Jog, DoesNotCloseOnANeighbourInsideKeepOut) {
  const std::vector<VehicleState> others{at(0.3, 0.0)};
  // Straight at it: nothing left. Diagonal: the x part (towards it) is removed, y stays.
  EXPECT_NEAR(jog_velocity(Vec3(0.2, 0.0, 0.0), at(0, 0), others, 0.35, 0.5).norm(), 0.0, 1e-12);
  const Vec3 v = jog_velocity(Vec3(0.2, 0.1, 0.0), at(0, 0), others, 0.35, 0.5);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 0.1, 1e-12);
  // Away from it: unchanged.
  EXPECT_EQ(jog_velocity(Vec3(-0.2, 0.0, 0.0), at(0, 0), others, 0.35, 0.5), Vec3(-0.2, 0.0, 0.0));
}

TEST(Jog, NeighbourOutsideKeepOutIgnored) {
  const std::vector<VehicleState> others{at(0.6, 0.0)};
  EXPECT_EQ(jog_velocity(Vec3(0.2, 0.0, 0.0), at(0, 0), others, 0.35, 0.5), Vec3(0.2, 0.0, 0.0));
}

TEST(Jog, NonFiniteRequestHovers) {
  EXPECT_EQ(jog_velocity(Vec3(std::nan(""), 0.0, 0.0), at(0, 0), {}, 0.35, 0.5), Vec3::Zero());
}

}  // namespace
}  // namespace flock::core
