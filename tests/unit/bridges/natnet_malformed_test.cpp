// Truncated, inconsistent and hostile datagrams are rejected with a reason and never read out of
// bounds (run these under the debug preset's AddressSanitizer as well). Offsets are those of the
// real mocapframe_packet_v3.bin, read from its hex dump.

#include "flock/natnet/parser.hpp"
#include "natnet_test_support.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace flock::natnet {
namespace {

constexpr Version kV30{3, 0, 0, 0};
constexpr std::size_t kOtherMarkerCountAt = 12;
constexpr std::size_t kRigidBodyCountAt = 0x4c;
constexpr std::size_t kLabeledMarkerCountAt = 0x7a;
constexpr std::size_t kEndOfDataAt = 0x14c;

std::vector<std::byte> real_frame() { return test::read_file("mocapframe_packet_v3.bin"); }

void put_i32(std::vector<std::byte>& packet, std::size_t at, std::int32_t value) {
  std::memcpy(packet.data() + at, &value, 4);
}

void set_payload_length(std::vector<std::byte>& packet) {
  const auto n = static_cast<std::uint16_t>(packet.size() - 4);
  std::memcpy(packet.data() + 2, &n, 2);
}

TEST(NatNetMalformed, EveryTruncationOfTheRealFrameIsALengthMismatch) {
  const auto full = real_frame();

  for (std::size_t n = 0; n < full.size(); ++n) {
    const std::span<const std::byte> cut(full.data(), n);

    const auto sut = parse_frame_of_data(cut, kV30);

    ASSERT_FALSE(sut.has_value()) << "prefix of " << n << " bytes";
    EXPECT_EQ(sut.error().reason, n < 4 ? ParseErrorReason::truncated : ParseErrorReason::length_mismatch);
  }
}

TEST(NatNetMalformed, EveryTruncationWithAConsistentHeaderIsRejected) {
  const auto full = real_frame();

  for (std::size_t n = 4; n < full.size(); ++n) {
    std::vector<std::byte> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    set_payload_length(cut);

    const auto sut = parse_frame_of_data(cut, kV30);

    ASSERT_FALSE(sut.has_value()) << "prefix of " << n << " bytes";
    EXPECT_NE(sut.error().reason, ParseErrorReason::length_mismatch);
  }
}

TEST(NatNetMalformed, HugeCountIsRejectedBeforeAnyAllocation) {
  auto packet = real_frame();
  put_i32(packet, kOtherMarkerCountAt, 0x7fffffff);

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::count_exceeds_data);
}

TEST(NatNetMalformed, NegativeCountIsRejected) {
  auto packet = real_frame();
  put_i32(packet, kRigidBodyCountAt, -1);

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::negative_count);
}

TEST(NatNetMalformed, OneMoreLabeledMarkerThanSentIsRejected) {
  auto packet = real_frame();
  put_i32(packet, kLabeledMarkerCountAt, 7);

  const auto sut = parse_frame_of_data(packet, kV30);

  EXPECT_FALSE(sut.has_value());
}

TEST(NatNetMalformed, OneFewerOtherMarkerShiftsTheStreamAndIsRejected) {
  auto packet = real_frame();
  put_i32(packet, kOtherMarkerCountAt, 4);

  const auto sut = parse_frame_of_data(packet, kV30);

  EXPECT_FALSE(sut.has_value());
}

TEST(NatNetMalformed, NonZeroEndOfDataIsRejected) {
  auto packet = real_frame();
  put_i32(packet, kEndOfDataAt, 1);

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::bad_end_marker);
}

TEST(NatNetMalformed, TrailingBytesAfterEndOfDataAreRejected) {
  auto packet = real_frame();
  packet.push_back(std::byte{0});
  set_payload_length(packet);

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::trailing_bytes);
}

TEST(NatNetMalformed, ServerInfoAsFrameIsAnUnexpectedId) {
  const auto sut = parse_frame_of_data(test::read_file("serverinfo_packet_v3.bin"), kV30);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::unexpected_message_id);
}

TEST(NatNetMalformed, NatNetOneIsUnsupported) {
  const auto sut = parse_frame_of_data(real_frame(), Version{1, 4, 0, 0});

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::unsupported_version);
}

TEST(NatNetMalformed, ServerNameWithoutNulIsRejected) {
  auto packet = test::read_file("serverinfo_packet_v3.bin");
  for (std::size_t i = 4; i < 4 + kFixedNameBytes; ++i) packet[i] = std::byte{'A'};

  const auto sut = parse_server_info(packet);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::unterminated_string);
}

TEST(NatNetMalformed, MarkerSetNameRunningToTheEndIsRejected) {
  // frame number, count 1, then a name with no NUL up to the end of the datagram.
  std::vector<std::byte> packet{std::byte{7}, std::byte{0}, std::byte{0}, std::byte{0}};
  for (int i = 0; i < 4; ++i) packet.push_back(std::byte{0});
  packet.insert(packet.end(), {std::byte{1}, std::byte{0}, std::byte{0}, std::byte{0}});
  for (int i = 0; i < 40; ++i) packet.push_back(std::byte{'x'});
  set_payload_length(packet);

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::unterminated_string);
}

TEST(NatNetMalformed, ServerInfoOfAnOddLengthIsRejected) {
  auto packet = test::read_file("serverinfo_packet_v3.bin");
  packet.pop_back();
  set_payload_length(packet);

  const auto sut = parse_server_info(packet);

  ASSERT_FALSE(sut.has_value());
  EXPECT_EQ(sut.error().reason, ParseErrorReason::length_mismatch);
}

TEST(NatNetMalformed, DecoderCountsRejectsByReason) {
  Decoder sut(kV30);
  auto negative = real_frame();
  put_i32(negative, kRigidBodyCountAt, -5);
  auto bad_end = real_frame();
  put_i32(bad_end, kEndOfDataAt, 9);
  const auto good = real_frame();

  (void)sut.decode(negative);
  (void)sut.decode(bad_end);
  (void)sut.decode(bad_end);
  (void)sut.decode(std::span<const std::byte>(good.data(), 3));
  (void)sut.decode(good);

  EXPECT_EQ(sut.stats().rejected(ParseErrorReason::negative_count), 1U);
  EXPECT_EQ(sut.stats().rejected(ParseErrorReason::bad_end_marker), 2U);
  EXPECT_EQ(sut.stats().rejected(ParseErrorReason::truncated), 1U);
  EXPECT_EQ(sut.stats().rejected_total(), 4U);
  EXPECT_EQ(sut.stats().frames_accepted, 1U);
}

TEST(NatNetMalformed, ErrorMessageNamesTheField) {
  auto packet = real_frame();
  put_i32(packet, kRigidBodyCountAt, -1);

  const auto sut = parse_frame_of_data(packet, kV30);

  ASSERT_FALSE(sut.has_value());
  EXPECT_NE(sut.error().message.find("rigid body count"), std::string::npos) << sut.error().message;
}

}  // namespace
}  // namespace flock::natnet
