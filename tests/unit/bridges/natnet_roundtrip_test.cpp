// Round trips through the test-side packer (natnet_test_support.hpp), written from the
// FRAMEOFDATA table: NatNet 4.1 with section sizes, assets and the precision timestamp, and the
// version-dependent fields of 2.x and 4.0.

#include "flock/natnet/parser.hpp"
#include "natnet_test_support.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace flock::natnet {
namespace {

constexpr Version kV41{4, 1, 0, 0};

FrameOfData sample_frame() {
  FrameOfData f;
  f.frame_number = 4242;
  f.marker_sets.push_back(MarkerSet{"drone_a", {{1.0F, 2.0F, 3.0F}, {4.0F, 5.0F, 6.0F}}});
  f.other_markers_m = {{0.5F, 0.25F, -0.125F}};
  RigidBody rb;
  rb.id = 7;
  rb.position_m = {0.1F, 1.2F, -0.3F};
  rb.orientation = {0.0F, 0.70710677F, 0.0F, 0.70710677F};
  rb.mean_error_m = 0.001F;
  rb.params = 0x0001;
  f.rigid_bodies.push_back(rb);
  RigidBody lost = rb;
  lost.id = 8;
  lost.params = 0x0000;
  f.rigid_bodies.push_back(lost);
  Skeleton sk;
  sk.id = 3;
  sk.rigid_bodies.push_back(rb);
  f.skeletons.push_back(sk);
  Asset asset;
  asset.id = 11;
  asset.rigid_bodies.push_back(AssetRigidBody{21, {1.0F, 1.0F, 1.0F}, {0.0F, 0.0F, 0.0F, 1.0F}, 0.002F, 0x0001});
  asset.markers.push_back(AssetMarker{31, {2.0F, 2.0F, 2.0F}, 0.014F, 0x0004, 0.0003F});
  asset.markers.push_back(AssetMarker{32, {3.0F, 2.0F, 2.0F}, 0.015F, 0x0004, 0.0004F});
  f.assets.push_back(asset);
  f.labeled_markers.push_back(LabeledMarker{(2 << 16) | 5, {0.1F, 0.2F, 0.3F}, 0.02F, 0x0002, 0.0001F});
  f.force_plates.push_back(AnalogDevice{1, {{1.0F, 2.0F}, {3.0F}}});
  f.devices.push_back(AnalogDevice{2, {{9.0F}}});
  f.timecode = 0x01020304;
  f.timecode_sub = 5;
  f.timestamp_s = 12345.678901;
  f.hires_stamps = HiResStamps{1000, 2000, 3000};
  f.precision_timestamp = PrecisionTimestamp{1700000000U, 0x80000000U};
  f.params = 0x0003;
  return f;
}

TEST(NatNetRoundTrip, V41SectionSizesAreTheHandCountedBytes) {
  test::Packer packer(kV41);
  const auto packet = packer.pack(sample_frame());

  const auto sut = parse_frame_of_data(packet, kV41);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_TRUE(sut->section_sizes.has_value());
  const SectionSizes& s = *sut->section_sizes;
  EXPECT_EQ(s.marker_sets, 8 + 4 + 2 * 12);   // "drone_a\0", count, 2 markers
  EXPECT_EQ(s.other_markers, 12);
  EXPECT_EQ(s.rigid_bodies, 2 * (4 + 12 + 16 + 4 + 2));
  EXPECT_EQ(s.skeletons, 4 + 4 + 38);
  EXPECT_EQ(s.assets, 4 + 4 + 38 + 4 + 2 * 26);
  EXPECT_EQ(s.labeled_markers, 26);
  EXPECT_EQ(s.force_plates, 4 + 4 + (4 + 8) + (4 + 4));
  EXPECT_EQ(s.devices, 4 + 4 + (4 + 4));
  EXPECT_EQ(packer.section_sizes(), (std::vector<std::int32_t>{36, 12, 76, 46, 102, 26, 28, 16}));
}

TEST(NatNetRoundTrip, V41AssetsSurviveTheRoundTrip) {
  const FrameOfData in = sample_frame();
  const auto packet = test::Packer(kV41).pack(in);

  const auto sut = parse_frame_of_data(packet, kV41);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_EQ(sut->assets.size(), 1U);
  const Asset& a = sut->assets[0];
  EXPECT_EQ(a.id, 11);
  ASSERT_EQ(a.rigid_bodies.size(), 1U);
  EXPECT_EQ(a.rigid_bodies[0].id, 21);
  EXPECT_FLOAT_EQ(a.rigid_bodies[0].mean_error_m, 0.002F);
  EXPECT_EQ(a.rigid_bodies[0].params, 0x0001);
  ASSERT_EQ(a.markers.size(), 2U);
  EXPECT_EQ(a.markers[1].id, 32);
  EXPECT_FLOAT_EQ(a.markers[1].position_m.x, 3.0F);
  EXPECT_FLOAT_EQ(a.markers[1].size_m, 0.015F);
  EXPECT_EQ(a.markers[1].params, 0x0004);
  EXPECT_FLOAT_EQ(a.markers[1].residual_m, 0.0004F);
}

TEST(NatNetRoundTrip, V41PrecisionTimestampAndSuffixSurvive) {
  const auto packet = test::Packer(kV41).pack(sample_frame());

  const auto sut = parse_frame_of_data(packet, kV41);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_TRUE(sut->precision_timestamp.has_value());
  EXPECT_EQ(sut->precision_timestamp->seconds, 1700000000U);
  EXPECT_EQ(sut->precision_timestamp->fraction, 0x80000000U);
  EXPECT_DOUBLE_EQ(sut->timestamp_s, 12345.678901);
  EXPECT_EQ(sut->hires_stamps->transmit_ticks, 3000U);
  EXPECT_EQ(sut->timecode, 0x01020304U);
  EXPECT_EQ(sut->timecode_sub, 5U);
  EXPECT_TRUE(sut->is_recording());
  EXPECT_TRUE(sut->tracked_models_changed());
}

TEST(NatNetRoundTrip, V41RigidBodiesKeepTheirTrackingFlag) {
  const auto packet = test::Packer(kV41).pack(sample_frame());

  const auto sut = parse_frame_of_data(packet, kV41);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_EQ(sut->rigid_bodies.size(), 2U);
  EXPECT_TRUE(sut->rigid_bodies[0].tracking_valid);
  EXPECT_FALSE(sut->rigid_bodies[1].tracking_valid);
  EXPECT_FLOAT_EQ(sut->rigid_bodies[0].orientation.y, 0.70710677F);
  ASSERT_EQ(sut->skeletons.size(), 1U);
  EXPECT_EQ(sut->skeletons[0].rigid_bodies[0].id, 7);
  EXPECT_EQ(sut->force_plates[0].channels, (std::vector<std::vector<float>>{{1.0F, 2.0F}, {3.0F}}));
  EXPECT_EQ(sut->devices[0].channels, (std::vector<std::vector<float>>{{9.0F}}));
  EXPECT_EQ(sut->marker_sets[0].name, "drone_a");
}

TEST(NatNetRoundTrip, V41WrongSectionSizeIsRejected) {
  test::Packer packer(kV41);
  auto packet = packer.pack(sample_frame());
  const std::size_t rigid_body_size_at = packer.section_size_offsets()[2];
  const std::int32_t wrong = 76 - 2;
  std::memcpy(packet.data() + rigid_body_size_at, &wrong, 4);

  const auto sut = parse_frame_of_data(packet, kV41);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::section_size_mismatch);
}

TEST(NatNetRoundTrip, V41WrongSectionSizeIsAcceptedWhenTheCheckIsOff) {
  test::Packer packer(kV41);
  auto packet = packer.pack(sample_frame());
  const std::int32_t wrong = 1;
  std::memcpy(packet.data() + packer.section_size_offsets()[0], &wrong, 4);

  const auto sut = parse_frame_of_data(packet, kV41, FrameParseOptions{.check_section_sizes = false});

  EXPECT_TRUE(sut.has_value());
}

TEST(NatNetRoundTrip, V41FrameIsTheHandCountedLength) {
  // 4 header + 4 frame number + 8 × (4 count + 4 size) + section bytes 342 + 4+4 timecode
  // + 8 timestamp + 24 hi-res + 8 precision + 2 params + 4 end = 480.
  const auto packet = test::Packer(kV41).pack(sample_frame());

  EXPECT_EQ(packet.size(), 4U + 4U + 64U + 342U + 8U + 8U + 24U + 8U + 2U + 4U);
}

TEST(NatNetRoundTrip, V40HasNoSectionSizesNoAssetsNoPrecisionTimestamp) {
  constexpr Version v40{4, 0, 0, 0};
  const auto packet = test::Packer(v40).pack(sample_frame());

  const auto sut = parse_frame_of_data(packet, v40);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_FALSE(sut->section_sizes.has_value());
  EXPECT_TRUE(sut->assets.empty());
  EXPECT_FALSE(sut->precision_timestamp.has_value());
  EXPECT_EQ(sut->labeled_markers.size(), 1U);
}

TEST(NatNetRoundTrip, V41PacketReadAs40IsRejected) {
  const auto packet = test::Packer(kV41).pack(sample_frame());

  const auto sut = parse_frame_of_data(packet, Version{4, 0, 0, 0});

  EXPECT_FALSE(sut.has_value());
}

TEST(NatNetRoundTrip, V25HasLatencyFloatTimestampAndLegacyRigidBodyMarkers) {
  constexpr Version v25{2, 5, 0, 0};
  FrameOfData in = sample_frame();
  in.rigid_bodies[0].legacy_marker_count = 3;
  in.software_latency = 0.004F;
  in.timestamp_s = 12.5;  // exact in float
  const auto packet = test::Packer(v25).pack(in);

  const auto sut = parse_frame_of_data(packet, v25);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_EQ(sut->rigid_bodies[0].legacy_marker_count, 3);
  EXPECT_TRUE(sut->rigid_bodies[1].tracking_valid);  // no params before 2.6
  ASSERT_TRUE(sut->software_latency.has_value());
  EXPECT_FLOAT_EQ(*sut->software_latency, 0.004F);
  EXPECT_DOUBLE_EQ(sut->timestamp_s, 12.5);
  EXPECT_FALSE(sut->hires_stamps.has_value());
  EXPECT_TRUE(sut->force_plates.empty());  // >= 2.9 only
  EXPECT_EQ(sut->params, 0);               // >= 2.6 only
  EXPECT_EQ(sut->labeled_markers.size(), 1U);
}

TEST(NatNetRoundTrip, V29HasForcePlatesButNoDevices) {
  constexpr Version v29{2, 9, 0, 0};
  const auto packet = test::Packer(v29).pack(sample_frame());

  const auto sut = parse_frame_of_data(packet, v29);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_EQ(sut->force_plates.size(), 1U);
  EXPECT_TRUE(sut->devices.empty());
  EXPECT_TRUE(sut->software_latency.has_value());
  EXPECT_FALSE(sut->rigid_bodies[1].tracking_valid);
}

TEST(NatNetRoundTrip, V20HasNoSkeletonsNoLabeledMarkers) {
  constexpr Version v20{2, 0, 0, 0};
  const auto packet = test::Packer(v20).pack(sample_frame());

  const auto sut = parse_frame_of_data(packet, v20);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_TRUE(sut->skeletons.empty());
  EXPECT_TRUE(sut->labeled_markers.empty());
  EXPECT_EQ(sut->rigid_bodies.size(), 2U);
}

}  // namespace
}  // namespace flock::natnet
