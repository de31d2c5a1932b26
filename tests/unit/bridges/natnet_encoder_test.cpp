// The server-side encoder (used to emulate Motive): byte-exact against the real 3.0 packets,
// byte-exact against the independent test-side packer for 4.1, and the inverse ENU conversion.

#include "flock/natnet/encoder.hpp"
#include "flock/natnet/parser.hpp"
#include "natnet_test_support.hpp"

#include <gtest/gtest.h>

namespace flock::natnet {
namespace {

constexpr Version kV30{3, 0, 0, 0};

TEST(NatNetEncoder, ReEncodingTheRealFrameGivesTheSameBytes) {
  const auto real = test::read_file("mocapframe_packet_v3.bin");
  const auto parsed = parse_frame_of_data(real, kV30);
  ASSERT_TRUE(parsed.has_value());

  const auto sut = encode_frame_of_data(*parsed, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error();
  EXPECT_EQ(*sut, real);
}

TEST(NatNetEncoder, ReEncodingTheOccludedFrameGivesTheSameBytes) {
  const auto real = test::read_file("mocapframe_packet_occluded_v3.bin");
  const auto parsed = parse_frame_of_data(real, kV30);
  ASSERT_TRUE(parsed.has_value());

  const auto sut = encode_frame_of_data(*parsed, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error();
  EXPECT_EQ(*sut, real);
}

TEST(NatNetEncoder, ServerInfoMatchesTheRealFieldsAndParsesBack) {
  ServerInfo info;
  info.app_name = "Motive";
  info.app_version = {2, 1, 0, 0};
  info.natnet_version = kV30;
  info.has_connection_info = true;
  info.hires_clock_hz = 3312787;
  info.data_port = 1511;
  info.is_multicast = true;
  info.multicast_group = {239, 255, 42, 99};
  const auto real = test::read_file("serverinfo_packet_v3.bin");

  const auto sut = encode_server_info(info);

  ASSERT_EQ(sut.size(), real.size());
  // The real name field holds bytes after its NUL; compare everything but the name's tail.
  EXPECT_TRUE(std::equal(sut.begin(), sut.begin() + 11, real.begin()));
  EXPECT_TRUE(std::equal(sut.begin() + 4 + 256, sut.end(), real.begin() + 4 + 256));
  const auto back = parse_server_info(sut);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->natnet_version, kV30);
  EXPECT_EQ(back->multicast_group, info.multicast_group);
}

TEST(NatNetEncoder, V41FrameEqualsTheTestSidePackerByteForByte) {
  constexpr Version v41{4, 1, 0, 0};
  FrameOfData f;
  f.frame_number = 9;
  f.marker_sets.push_back(MarkerSet{"uav", {{1.0F, 2.0F, 3.0F}}});
  RigidBody rb;
  rb.id = 4;
  rb.position_m = {0.5F, 1.0F, -2.0F};
  rb.params = 0x0001;
  f.rigid_bodies = {rb};
  Asset a;
  a.id = 1;
  a.rigid_bodies.push_back(AssetRigidBody{2, {1.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 0.0F, 1.0F}, 0.01F, 1});
  a.markers.push_back(AssetMarker{3, {0.0F, 1.0F, 0.0F}, 0.02F, 4, 0.001F});
  f.assets = {a};
  f.timestamp_s = 3.25;
  f.hires_stamps = HiResStamps{1, 2, 3};
  f.precision_timestamp = PrecisionTimestamp{7, 8};

  const auto sut = encode_frame_of_data(f, v41);

  ASSERT_TRUE(sut.has_value()) << sut.error();
  EXPECT_EQ(*sut, test::Packer(v41).pack(f));
}

TEST(NatNetEncoder, ModelDefRoundTripsForEveryVersion) {
  const std::vector<RigidBodyDescription> bodies{
      RigidBodyDescription{"uav1", 1, -1, {0.0F, 0.0F, 0.0F}, {{0.01F, 0.0F, 0.0F}, {0.0F, 0.02F, 0.0F}}},
      RigidBodyDescription{"uav2", 2, -1, {0.0F, 0.0F, 0.0F}, {}}};

  for (const Version v : {Version{2, 9, 0, 0}, Version{3, 0, 0, 0}, Version{4, 0, 0, 0}, Version{4, 1, 0, 0}}) {
    const auto packet = encode_model_def(bodies, v);
    ASSERT_TRUE(packet.has_value());

    const auto sut = parse_model_def(*packet, v);

    ASSERT_TRUE(sut.has_value()) << v.major << "." << v.minor << ": " << sut.error().message;
    ASSERT_EQ(sut->rigid_bodies.size(), 2U);
    EXPECT_EQ(sut->rigid_bodies[1].name, "uav2");
    EXPECT_EQ(sut->rigid_bodies[0].marker_positions_m.size(), v.at_least(3, 0) ? 2U : 0U);
  }
}

TEST(NatNetEncoder, UntrackedBodyIsEncodedWithTheValidBitClear) {
  FrameOfData f;
  RigidBody rb;
  rb.tracking_valid = false;
  rb.params = 0x0001;
  f.rigid_bodies = {rb};

  const auto packet = encode_frame_of_data(f, kV30);
  const auto sut = parse_frame_of_data(*packet, kV30);

  ASSERT_TRUE(sut.has_value());
  EXPECT_FALSE(sut->rigid_bodies[0].tracking_valid);
}

TEST(NatNetEncoder, OversizedFrameIsRefused) {
  FrameOfData f;
  f.other_markers_m.resize(6000);  // 72 000 bytes

  EXPECT_FALSE(encode_frame_of_data(f, kV30).has_value());
}

TEST(NatNetEncoder, FromEnuInvertsToEnuForBothAxes) {
  const Vec3f p{1.0F, 2.0F, 3.0F};
  const Quatf q{0.1F, 0.2F, 0.3F, 0.9273618F};

  for (const UpAxis up : {UpAxis::y, UpAxis::z}) {
    const auto p_back = position_from_enu(position_to_enu(p, up), up);
    const auto q_back = orientation_from_enu(orientation_to_enu(q, up), up);

    EXPECT_FLOAT_EQ(p_back.x, p.x);
    EXPECT_FLOAT_EQ(p_back.y, p.y);
    EXPECT_FLOAT_EQ(p_back.z, p.z);
    EXPECT_NEAR(q_back.x, q.x, 1e-6);
    EXPECT_NEAR(q_back.y, q.y, 1e-6);
    EXPECT_NEAR(q_back.z, q.z, 1e-6);
    EXPECT_NEAR(q_back.w, q.w, 1e-6);
  }
}

}  // namespace
}  // namespace flock::natnet
