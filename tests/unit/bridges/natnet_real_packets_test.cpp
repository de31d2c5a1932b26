// The real NatNet 3.0 / Motive 2.1 packets from python_natnet: every expected value listed in
// protocols.md, plus values read by hand from the hex dump.

#include "flock/natnet/commands.hpp"
#include "flock/natnet/parser.hpp"
#include "natnet_test_support.hpp"

#include <gtest/gtest.h>

namespace flock::natnet {
namespace {

constexpr Version kV30{3, 0, 0, 0};
constexpr float kTol = 1e-6F;

TEST(NatNetRealPackets, MocapFrameHasTheDocumentedFrameAndCounts) {
  const auto packet = test::read_file("mocapframe_packet_v3.bin");
  ASSERT_EQ(packet.size(), 336U);

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_EQ(sut->frame_number, 162734);
  EXPECT_EQ(sut->marker_sets.size(), 0U);
  EXPECT_EQ(sut->other_markers_m.size(), 5U);
  EXPECT_EQ(sut->rigid_bodies.size(), 1U);
  EXPECT_EQ(sut->skeletons.size(), 0U);
  EXPECT_EQ(sut->labeled_markers.size(), 6U);
  EXPECT_EQ(sut->force_plates.size(), 0U);
  EXPECT_EQ(sut->devices.size(), 0U);
  EXPECT_FALSE(sut->software_latency.has_value());
  EXPECT_FALSE(sut->precision_timestamp.has_value());
  EXPECT_FALSE(sut->section_sizes.has_value());
}

TEST(NatNetRealPackets, MocapFrameRigidBodyMatchesTheDocumentedPose) {
  const auto packet = test::read_file("mocapframe_packet_v3.bin");

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_EQ(sut->rigid_bodies.size(), 1U);
  const RigidBody& rb = sut->rigid_bodies[0];
  EXPECT_EQ(rb.id, 2);
  EXPECT_NEAR(rb.position_m.x, 0.1744466F, kTol);
  EXPECT_NEAR(rb.position_m.y, 1.4471314F, kTol);
  EXPECT_NEAR(rb.position_m.z, -0.7343040F, kTol);
  EXPECT_NEAR(rb.orientation.x, -0.05459423F, kTol);
  EXPECT_NEAR(rb.orientation.y, 0.5099482F, kTol);
  EXPECT_NEAR(rb.orientation.z, 0.04370357F, kTol);
  EXPECT_NEAR(rb.orientation.w, -0.8573577F, kTol);
  EXPECT_NEAR(rb.mean_error_m, 0.0005152203F, 1e-10F);
  EXPECT_TRUE(rb.tracking_valid);
  EXPECT_EQ(rb.params, 0x0001);
}

TEST(NatNetRealPackets, MocapFrameLabeledMarkersDecodeModelAndMarkerIds) {
  const auto packet = test::read_file("mocapframe_packet_v3.bin");

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_EQ(sut->labeled_markers.size(), 6U);
  EXPECT_EQ(sut->labeled_markers.front().model_id(), 2);
  EXPECT_EQ(sut->labeled_markers.front().marker_id(), 1);
  EXPECT_EQ(sut->labeled_markers.back().model_id(), 0);
  EXPECT_EQ(sut->labeled_markers.back().marker_id(), 50007);
  // Bytes 0x82..0x8d of the dump: the first labeled marker equals other marker 0.
  EXPECT_FLOAT_EQ(sut->labeled_markers.front().position_m.x, sut->other_markers_m.front().x);
  // Marker params from the dump: 0x000a = point-cloud solved (0x02) | has model (0x08), and the
  // unlabeled last one 0x0012 = point-cloud solved | unlabeled (0x10). SampleClient prints
  // Occluded=0, PCSolved=1, ModelSolved=0 for both.
  EXPECT_EQ(sut->labeled_markers.front().params, 0x000a);
  EXPECT_EQ(sut->labeled_markers.back().params, 0x0012);
}

TEST(NatNetRealPackets, MocapFrameTimingMatchesTheDocumentedStamps) {
  const auto packet = test::read_file("mocapframe_packet_v3.bin");

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_NEAR(sut->timestamp_s, 1356.1167, 1e-4);
  ASSERT_TRUE(sut->hires_stamps.has_value());
  EXPECT_EQ(sut->hires_stamps->camera_mid_exposure_ticks, 1416497730518ULL);
  EXPECT_EQ(sut->hires_stamps->data_received_ticks, 1416497745808ULL);
  EXPECT_EQ(sut->hires_stamps->transmit_ticks, 1416497748722ULL);
  EXPECT_EQ(sut->params, 0);
  EXPECT_EQ(sut->timecode, 0U);
  EXPECT_EQ(sut->timecode_sub, 0U);
}

TEST(NatNetRealPackets, OccludedFrameHasTwoNamedMarkerSets) {
  const auto packet = test::read_file("mocapframe_packet_occluded_v3.bin");

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  ASSERT_EQ(sut->marker_sets.size(), 2U);
  // Names and counts read from the hex dump: "FakeTree" and "all", 5 markers each.
  EXPECT_EQ(sut->marker_sets[0].name, "FakeTree");
  EXPECT_EQ(sut->marker_sets[0].markers_m.size(), 5U);
  EXPECT_EQ(sut->marker_sets[1].name, "all");
  EXPECT_EQ(sut->marker_sets[1].markers_m.size(), 5U);
  EXPECT_EQ(sut->frame_number, 0x041acf);
}

TEST(NatNetRealPackets, ServerInfoCarriesMotiveAndNatNetVersions) {
  const auto packet = test::read_file("serverinfo_packet_v3.bin");

  const auto sut = parse_server_info(packet);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_EQ(sut->app_name, "Motive");
  EXPECT_EQ(sut->app_version, (std::array<std::uint8_t, 4>{2, 1, 0, 0}));
  EXPECT_EQ(sut->natnet_version, (Version{3, 0, 0, 0}));
  ASSERT_TRUE(sut->has_connection_info);
  EXPECT_EQ(sut->hires_clock_hz, 3312787U);
  EXPECT_EQ(sut->data_port, 1511);
  EXPECT_TRUE(sut->is_multicast);
  EXPECT_EQ(sut->multicast_group, (std::array<std::uint8_t, 4>{239, 255, 42, 99}));
}

TEST(NatNetRealPackets, ModelDefHasRaceQuadRigidBodyWithId2) {
  const auto packet = test::read_file("modeldef_packet_v3.bin");

  const auto sut = parse_model_def(packet, kV30);

  ASSERT_TRUE(sut.has_value()) << sut.error().message;
  EXPECT_EQ(sut->description_count, 3);
  ASSERT_EQ(sut->rigid_bodies.size(), 1U);
  EXPECT_EQ(sut->rigid_bodies[0].name, "RaceQuad");
  EXPECT_EQ(sut->rigid_bodies[0].id, 2);
  EXPECT_EQ(sut->rigid_bodies[0].parent_id, -1);
  EXPECT_EQ(sut->rigid_bodies[0].marker_positions_m.size(), 5U);
  ASSERT_EQ(sut->marker_sets.size(), 2U);
  EXPECT_EQ(sut->marker_sets[0].name, "RaceQuad");
  EXPECT_EQ(sut->marker_sets[0].marker_names,
            (std::vector<std::string>{"Marker1", "Marker2", "Marker3", "Marker4", "Marker5"}));
  EXPECT_EQ(sut->marker_sets[1].name, "all");
  EXPECT_EQ(sut->marker_sets[1].marker_names.back(), "RaceQuad_5");
  EXPECT_FALSE(sut->stopped_at_type.has_value());
}

TEST(NatNetRealPackets, ConnectEncoderReproducesTheRealConnectPacket) {
  const auto expected = test::read_file("connect_packet_v3.bin");

  const auto sut = encode_connect("NatNetLib", {3, 0, 0, 0}, {3, 0, 0, 0});

  EXPECT_EQ(sut, expected);
}

TEST(NatNetRealPackets, DiscoveryIsTheConnectBodyWithId14) {
  const auto expected = test::read_file("discovery_packet_v3.bin");

  const auto sut = encode_connect("NatNetLib", {3, 0, 0, 0}, {3, 0, 0, 0}, MessageId::discovery);

  EXPECT_EQ(sut, expected);
}

TEST(NatNetRealPackets, RequestModelDefEncoderReproducesTheRealPacket) {
  const auto expected = test::read_file("requestmodeldef_packet_v3.bin");

  EXPECT_EQ(encode_request_model_def(), expected);
}

TEST(NatNetRealPackets, KeepAliveIsId10WithEmptyPayload) {
  const std::vector<std::byte> expected{std::byte{10}, std::byte{0}, std::byte{0}, std::byte{0}};

  EXPECT_EQ(encode_keep_alive(), expected);
}

TEST(NatNetRealPackets, EchoPacketsAreWellFormedOtherMessages) {
  Decoder sut(Version{3, 0, 0, 0});

  const auto request = sut.decode(test::read_file("echorequest_packet_v3.bin"));
  const auto response = sut.decode(test::read_file("echoresponse_packet_v3.bin"));

  ASSERT_TRUE(request.has_value());
  ASSERT_TRUE(response.has_value());
  EXPECT_EQ(std::get<OtherMessage>(*request).header.id, 12);
  EXPECT_EQ(std::get<OtherMessage>(*response).header.payload_bytes, 16);
  EXPECT_EQ(sut.stats().other_messages, 2U);
}

TEST(NatNetRealPackets, DecoderTakesTheVersionFromServerInfoThenParsesFrames) {
  Decoder sut;
  const auto frame = test::read_file("mocapframe_packet_v3.bin");

  const auto before = sut.decode(frame);
  const auto info = sut.decode(test::read_file("serverinfo_packet_v3.bin"));
  const auto after = sut.decode(frame);

  ASSERT_FALSE(before.has_value());
  EXPECT_EQ(before.error().reason, ParseErrorReason::unsupported_version);
  ASSERT_TRUE(info.has_value());
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(std::get<FrameOfData>(*after).frame_number, 162734);
  EXPECT_EQ(sut.stats().frames_accepted, 1U);
  EXPECT_EQ(sut.stats().rejected(ParseErrorReason::unsupported_version), 1U);
  EXPECT_EQ(sut.stats().rejected_total(), 1U);
}

TEST(NatNetRealPackets, VersionOverrideWinsOverServerInfo) {
  Decoder sut(Version{2, 5, 0, 0});

  (void)sut.decode(test::read_file("serverinfo_packet_v3.bin"));

  EXPECT_EQ(sut.version(), (Version{2, 5, 0, 0}));
}

}  // namespace
}  // namespace flock::natnet
