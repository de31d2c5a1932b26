// Motive -> ENU conversion with hand-computed values (see frame_conversion.hpp for the mapping).

#include "flock/natnet/body_map.hpp"
#include "flock/natnet/frame_conversion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace flock::natnet {
namespace {

constexpr double kTol = 1e-6;
constexpr float kS45 = 0.70710678F;  // sin 45° = cos 45°

TEST(NatNetFrameConversion, YUpPositionMapsToXMinusZY) {
  const auto sut = position_to_enu(Vec3f{1.0F, 2.0F, 3.0F}, UpAxis::y);

  EXPECT_NEAR(sut.x, 1.0, kTol);
  EXPECT_NEAR(sut.y, -3.0, kTol);
  EXPECT_NEAR(sut.z, 2.0, kTol);
}

TEST(NatNetFrameConversion, ZUpPositionIsUnchanged) {
  const auto sut = position_to_enu(Vec3f{1.0F, 2.0F, 3.0F}, UpAxis::z);

  EXPECT_NEAR(sut.x, 1.0, kTol);
  EXPECT_NEAR(sut.y, 2.0, kTol);
  EXPECT_NEAR(sut.z, 3.0, kTol);
}

TEST(NatNetFrameConversion, YUpRotationAboutMotiveUpIsAYawInEnu) {
  // 90° about Motive +y (its up axis): q = (0, sin45, 0, cos45) -> 90° about ENU +z.
  const auto sut = orientation_to_enu(Quatf{0.0F, kS45, 0.0F, kS45}, UpAxis::y);

  EXPECT_NEAR(sut.x, 0.0, kTol);
  EXPECT_NEAR(sut.y, 0.0, kTol);
  EXPECT_NEAR(sut.z, std::sqrt(0.5), kTol);
  EXPECT_NEAR(sut.w, std::sqrt(0.5), kTol);
  EXPECT_NEAR(yaw_enu_rad(sut), std::numbers::pi / 2.0, kTol);
}

TEST(NatNetFrameConversion, YUpRotationAboutMotiveZIsAboutEnuMinusY) {
  // 90° about Motive +z: q = (0, 0, sin45, cos45); Motive +z is ENU -y -> (0, -sin45, 0, cos45).
  const auto sut = orientation_to_enu(Quatf{0.0F, 0.0F, kS45, kS45}, UpAxis::y);

  EXPECT_NEAR(sut.x, 0.0, kTol);
  EXPECT_NEAR(sut.y, -std::sqrt(0.5), kTol);
  EXPECT_NEAR(sut.z, 0.0, kTol);
  EXPECT_NEAR(sut.w, std::sqrt(0.5), kTol);
}

TEST(NatNetFrameConversion, YUpConvertedOrientationRotatesVectorsLikeTheConvertedFrame) {
  // Motive: 90° about +y turns +x (1,0,0) into (0,0,-1). In ENU that is (0,1,0): +x turned to +y,
  // a CCW yaw of 90°, which is what the converted quaternion must do to ENU +x.
  const auto q = orientation_to_enu(Quatf{0.0F, kS45, 0.0F, kS45}, UpAxis::y);
  const auto rotated_motive = position_to_enu(Vec3f{0.0F, 0.0F, -1.0F}, UpAxis::y);
  // Rotate (1,0,0) by q: first column of the rotation matrix.
  const double x = 1.0 - 2.0 * (q.y * q.y + q.z * q.z);
  const double y = 2.0 * (q.x * q.y + q.w * q.z);
  const double z = 2.0 * (q.x * q.z - q.w * q.y);

  EXPECT_NEAR(x, rotated_motive.x, kTol);
  EXPECT_NEAR(y, rotated_motive.y, kTol);
  EXPECT_NEAR(z, rotated_motive.z, kTol);
}

TEST(NatNetFrameConversion, ZUpOrientationIsUnchangedButNormalised) {
  const auto sut = orientation_to_enu(Quatf{0.0F, 0.0F, 2.0F, 0.0F}, UpAxis::z);

  EXPECT_NEAR(sut.z, 1.0, kTol);
  EXPECT_NEAR(sut.w, 0.0, kTol);
  EXPECT_NEAR(std::abs(yaw_enu_rad(sut)), std::numbers::pi, kTol);
}

TEST(NatNetFrameConversion, RealFramePoseInEnu) {
  // Real rigid body 2 (protocols.md): Y-up (0.1744466, 1.4471314, -0.7343040) is ENU
  // (0.1744466, 0.7343040, 1.4471314): 1.45 m above the floor.
  const auto sut = position_to_enu(Vec3f{0.1744466F, 1.4471314F, -0.7343040F}, UpAxis::y);

  EXPECT_NEAR(sut.x, 0.1744466, 1e-6);
  EXPECT_NEAR(sut.y, 0.7343040, 1e-6);
  EXPECT_NEAR(sut.z, 1.4471314, 1e-6);
}

TEST(NatNetFrameConversion, UpAxisParsesYAndZOnly) {
  EXPECT_EQ(parse_up_axis("y"), UpAxis::y);
  EXPECT_EQ(parse_up_axis("Z"), UpAxis::z);
  EXPECT_FALSE(parse_up_axis("x").has_value());
  EXPECT_FALSE(parse_up_axis("").has_value());
}

TEST(NatNetBodyMap, ParsesRigidBodyColonVehicle) {
  const auto sut = parse_body_mapping("2:3");

  ASSERT_TRUE(sut.has_value());
  EXPECT_EQ(sut->rigid_body_id, 2);
  EXPECT_EQ(sut->vehicle_id, 3);
}

TEST(NatNetBodyMap, RejectsMalformedSpecs) {
  for (const char* bad : {"2", "2:", ":3", "a:3", "2:b", "2:0", "2:3:4", "2 :3", "99999999999:1"}) {
    EXPECT_FALSE(parse_body_mapping(bad).has_value()) << bad;
  }
}

TEST(NatNetBodyMap, VehicleIdsStopAt254LikeDdsIds) {
  EXPECT_TRUE(parse_body_mapping("2:254").has_value());
  for (const char* bad : {"2:255", "2:65535", "2:3x", "2:+3", "2x:3"}) {
    const auto sut = parse_body_mapping(bad);
    ASSERT_FALSE(sut.has_value()) << bad;
    EXPECT_NE(sut.error().find(bad), std::string::npos) << sut.error();
  }
  EXPECT_NE(parse_body_mapping("2:255").error().find("vehicle id '255' must be in 1..254"), std::string::npos);
}

TEST(NatNetBodyMap, RejectsDuplicateBodiesAndVehicles) {
  BodyMap sut;
  ASSERT_TRUE(sut.add({2, 3}).has_value());

  EXPECT_FALSE(sut.add({2, 4}).has_value());
  EXPECT_FALSE(sut.add({5, 3}).has_value());
  EXPECT_EQ(sut.size(), 1U);
}

TEST(NatNetBodyMap, UntrackedAndUnmappedBodiesGiveNoPose) {
  BodyMap map;
  ASSERT_TRUE(map.add({2, 3}).has_value());
  ASSERT_TRUE(map.add({4, 5}).has_value());
  FrameOfData frame;
  frame.frame_number = 10;
  frame.timestamp_s = 1.5;
  RigidBody tracked;
  tracked.id = 2;
  tracked.position_m = {1.0F, 2.0F, 3.0F};
  tracked.tracking_valid = true;
  RigidBody untracked = tracked;
  untracked.id = 4;
  untracked.tracking_valid = false;
  RigidBody unmapped = tracked;
  unmapped.id = 9;
  frame.rigid_bodies = {tracked, untracked, unmapped};

  const auto sut = extract_poses(frame, map, UpAxis::y);

  ASSERT_EQ(sut.poses.size(), 1U);
  EXPECT_EQ(sut.poses[0].vehicle_id, 3);
  EXPECT_EQ(sut.poses[0].frame_number, 10);
  EXPECT_NEAR(sut.poses[0].position_enu_m.y, -3.0, kTol);
  EXPECT_EQ(sut.untracked, 1U);
  EXPECT_EQ(sut.unmapped, 1U);
}

TEST(NatNetBodyMap, NonFinitePositionOrZeroQuaternionGivesNoPose) {
  BodyMap map;
  ASSERT_TRUE(map.add({1, 1}).has_value());
  ASSERT_TRUE(map.add({2, 2}).has_value());
  FrameOfData frame;
  RigidBody nan_body;
  nan_body.id = 1;
  nan_body.position_m.x = std::numeric_limits<float>::quiet_NaN();
  RigidBody zero_q;
  zero_q.id = 2;
  zero_q.orientation = {0.0F, 0.0F, 0.0F, 0.0F};
  frame.rigid_bodies = {nan_body, zero_q};

  const auto sut = extract_poses(frame, map, UpAxis::z);

  EXPECT_TRUE(sut.poses.empty());
  EXPECT_EQ(sut.invalid, 2U);
}

}  // namespace
}  // namespace flock::natnet

namespace flock::natnet {
namespace {

TEST(NatNetVersionFlag, ParsesMajorMinorAndFourParts) {
  EXPECT_EQ(parse_version("4.1"), (Version{4, 1, 0, 0}));
  EXPECT_EQ(parse_version("3.0.1.2"), (Version{3, 0, 1, 2}));
}

TEST(NatNetVersionFlag, RejectsMalformedOrUnsupported) {
  for (const char* bad : {"", "4", "4.", ".1", "4.1.0", "4.1.0.0.0", "1.9", "x.y", "4.-1", "4.1 "}) {
    EXPECT_FALSE(parse_version(bad).has_value()) << bad;
  }
}

}  // namespace
}  // namespace flock::natnet
