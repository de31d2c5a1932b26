// World ENU velocity -> rc a b c d, hand-computed for yaw 0°, 90°, 180° and the speed scale.

#include "flock/tello/rc_mapping.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

namespace flock::tello {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr RcScale kFullSpeed{100, 100.0};

TEST(TelloRcMapping, Yaw0EastIsForward) {
  // Facing +x (east): 0.5 m/s east is forward; at speed 100 cm/s that is 50 %.
  const auto sut = map_world_velocity_to_rc({0.5, 0.0, 0.0, 0.0}, 0.0, kFullSpeed);

  EXPECT_EQ(sut, (RcCommand{0, 50, 0, 0}));
}

TEST(TelloRcMapping, Yaw0NorthIsLeft) {
  const auto sut = map_world_velocity_to_rc({0.0, 0.3, 0.0, 0.0}, 0.0, kFullSpeed);

  EXPECT_EQ(sut, (RcCommand{-30, 0, 0, 0}));
}

TEST(TelloRcMapping, Yaw90EastIsRightNorthIsForward) {
  // Facing +y (north): east is to the right, north is forward.
  const auto east = map_world_velocity_to_rc({0.5, 0.0, 0.0, 0.0}, kPi / 2.0, kFullSpeed);
  const auto north = map_world_velocity_to_rc({0.0, 0.4, 0.0, 0.0}, kPi / 2.0, kFullSpeed);

  EXPECT_EQ(east, (RcCommand{50, 0, 0, 0}));
  EXPECT_EQ(north, (RcCommand{0, 40, 0, 0}));
}

TEST(TelloRcMapping, Yaw180EastIsBackNorthIsRight) {
  // Facing −x (west): east is backwards, north is to the right.
  const auto east = map_world_velocity_to_rc({0.5, 0.0, 0.0, 0.0}, kPi, kFullSpeed);
  const auto north = map_world_velocity_to_rc({0.0, 0.5, 0.0, 0.0}, kPi, kFullSpeed);

  EXPECT_EQ(east, (RcCommand{0, -50, 0, 0}));
  EXPECT_EQ(north, (RcCommand{50, 0, 0, 0}));
}

TEST(TelloRcMapping, Yaw90DiagonalAndClimb) {
  // Facing north, v = (0.2 E, 0.1 N, 0.3 up): right 20, forward 10, up 30.
  const auto sut = map_world_velocity_to_rc({0.2, 0.1, 0.3, 0.0}, kPi / 2.0, kFullSpeed);

  EXPECT_EQ(sut, (RcCommand{20, 10, 30, 0}));
}

TEST(TelloRcMapping, SpeedScaleDividesByTheSpeedSetting) {
  // speed 50 cm/s: 0.25 m/s forward is 50 %, 0.1 m/s down is −20 %.
  const auto sut = map_world_velocity_to_rc({0.25, 0.0, -0.1, 0.0}, 0.0, RcScale{50, 100.0});

  EXPECT_EQ(sut, (RcCommand{0, 50, -20, 0}));
}

TEST(TelloRcMapping, OutputIsClampedTo100) {
  const auto sut = map_world_velocity_to_rc({3.0, 0.0, -3.0, 0.0}, 0.0, RcScale{20, 100.0});

  EXPECT_EQ(sut, (RcCommand{0, 100, -100, 0}));
}

TEST(TelloRcMapping, CcwEnuYawRateIsNegativeD) {
  // 0.5 rad/s CCW = 28.65 °/s; with 100 °/s full scale d = −29 (CW positive).
  const auto sut = map_world_velocity_to_rc({0.0, 0.0, 0.0, 0.5}, 0.0, kFullSpeed);

  EXPECT_EQ(sut.d_yaw_cw_pct, -29);
}

TEST(TelloRcMapping, NonFiniteInputHovers) {
  const double nan = std::numeric_limits<double>::quiet_NaN();

  EXPECT_EQ(map_world_velocity_to_rc({nan, 0.0, 0.0, 0.0}, 0.0, kFullSpeed), kRcHover);
  EXPECT_EQ(map_world_velocity_to_rc({0.1, 0.0, 0.0, 0.0}, nan, kFullSpeed), kRcHover);
}

TEST(TelloRcMapping, FormatsAsTheSdkCommand) {
  EXPECT_EQ(format_rc(RcCommand{-5, 100, 0, 7}), "rc -5 100 0 7");
}

}  // namespace
}  // namespace flock::tello
