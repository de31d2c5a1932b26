// Replays traffic.pcapng (a real Motive 2.1 / NatNet 3.0 multicast stream) through the Decoder and
// cross-checks the frames against SampleClient_output.txt, the official client's printout of
// the same stream.

#include "flock/natnet/parser.hpp"
#include "natnet_test_support.hpp"

#include <gtest/gtest.h>

#include <map>
#include <sstream>

namespace flock::natnet {
namespace {

constexpr std::uint16_t kDataPort = 1511;
constexpr std::uint16_t kCommandPort = 1510;
constexpr std::size_t kFramesInCapture = 518;

struct CapturedStream {
  std::vector<test::UdpDatagram> data;     ///< from the server's data port
  std::vector<test::UdpDatagram> command;  ///< to/from the server's command port
};

CapturedStream load_capture() {
  const auto pcap = test::read_pcapng(test::read_file("traffic.pcapng"));
  CapturedStream out;
  for (const auto& d : pcap.udp) {
    if (d.src_port == kDataPort) out.data.push_back(d);
    if (d.src_port == kCommandPort || d.dst_port == kCommandPort) out.command.push_back(d);
  }
  return out;
}

/// One frame as printed by SampleClient (two decimals).
struct PrintedFrame {
  int frame_id = 0;
  double timestamp_s = 0.0;
  int rigid_body_id = 0;
  bool valid = false;
  std::array<double, 7> pose{};  // x y z qx qy qz qw
  std::vector<std::pair<int, int>> labeled;  // model id, marker id
  int other_markers = 0;
};

std::map<int, PrintedFrame> load_sample_client_output() {
  std::istringstream in(test::read_text("SampleClient_output.txt"));
  std::map<int, PrintedFrame> frames;
  PrintedFrame* current = nullptr;
  std::string line;
  bool next_is_pose = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    int a = 0;
    int b = 0;
    double t = 0.0;
    if (std::sscanf(line.c_str(), "FrameID : %d", &a) == 1) {
      current = &frames[a];
      current->frame_id = a;
    } else if (current == nullptr) {
      continue;
    } else if (std::sscanf(line.c_str(), "Timestamp : %lf", &t) == 1) {
      current->timestamp_s = t;
    } else if (std::sscanf(line.c_str(), "Other Markers [Count=%d]", &a) == 1) {
      current->other_markers = a;
    } else if (std::sscanf(line.c_str(), "Rigid Body [ID=%d  Error=%lf  Valid=%d]", &a, &t, &b) == 3) {
      current->rigid_body_id = a;
      current->valid = b != 0;
    } else if (line.starts_with("\tx\ty\tz")) {
      next_is_pose = true;
    } else if (next_is_pose) {
      auto& p = current->pose;
      next_is_pose = false;
      if (std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf %lf", &p[0], &p[1], &p[2], &p[3], &p[4], &p[5],
                      &p[6]) != 7) {
        ADD_FAILURE() << "unreadable pose line: " << line;
      }
    } else if (std::sscanf(line.c_str(), "Labeled Marker [ModelID=%d, MarkerID=%d", &a, &b) == 2) {
      current->labeled.emplace_back(a, b);
    }
  }
  return frames;
}

TEST(NatNetPcapReplay, CaptureHoldsExactly518FramesOfData) {
  const auto capture = load_capture();
  std::size_t frames = 0;

  for (const auto& d : capture.data) {
    const auto header = parse_header(d.payload);
    ASSERT_TRUE(header.has_value()) << header.error().message;
    if (header->id == static_cast<std::uint16_t>(MessageId::frame_of_data)) ++frames;
  }

  EXPECT_EQ(frames, kFramesInCapture);
}

TEST(NatNetPcapReplay, EveryFrameParsesWithoutARejectAfterTheCapturedServerInfo) {
  const auto capture = load_capture();
  Decoder sut;
  for (const auto& d : capture.command) {
    const auto header = parse_header(d.payload);
    if (header && header->id == static_cast<std::uint16_t>(MessageId::server_info)) (void)sut.decode(d.payload);
  }
  ASSERT_EQ(sut.version(), (Version{3, 0, 0, 0}));

  for (const auto& d : capture.data) {
    const auto result = sut.decode(d.payload);
    EXPECT_TRUE(result.has_value()) << result.error().message;
  }

  EXPECT_EQ(sut.stats().frames_accepted, kFramesInCapture);
  EXPECT_EQ(sut.stats().rejected_total(), 0U);
}

TEST(NatNetPcapReplay, CommandChannelMessagesParseWithoutReject) {
  const auto capture = load_capture();
  Decoder sut;

  for (const auto& d : capture.command) (void)sut.decode(d.payload);

  EXPECT_EQ(sut.stats().rejected_total(), 0U);
  EXPECT_EQ(sut.stats().server_infos_accepted, 2U);
  EXPECT_EQ(sut.stats().model_defs_accepted, 1U);
}

TEST(NatNetPcapReplay, FramesMatchTheOfficialClientPrintout) {
  const auto capture = load_capture();
  const auto printed = load_sample_client_output();
  ASSERT_EQ(printed.size(), 251U);
  constexpr double kPrintTol = 0.005 + 1e-6;
  std::size_t compared = 0;

  for (const auto& d : capture.data) {
    const auto frame = parse_frame_of_data(d.payload, Version{3, 0, 0, 0});
    ASSERT_TRUE(frame.has_value()) << frame.error().message;
    const auto it = printed.find(frame->frame_number);
    if (it == printed.end()) continue;
    const PrintedFrame& p = it->second;
    ++compared;
    EXPECT_NEAR(frame->timestamp_s, p.timestamp_s, kPrintTol) << "frame " << p.frame_id;
    EXPECT_EQ(static_cast<int>(frame->other_markers_m.size()), p.other_markers);
    ASSERT_EQ(frame->rigid_bodies.size(), 1U);
    const RigidBody& rb = frame->rigid_bodies[0];
    EXPECT_EQ(rb.id, p.rigid_body_id);
    EXPECT_EQ(rb.tracking_valid, p.valid);
    const std::array<double, 7> parsed{rb.position_m.x,  rb.position_m.y,  rb.position_m.z, rb.orientation.x,
                                       rb.orientation.y, rb.orientation.z, rb.orientation.w};
    for (std::size_t k = 0; k < 7; ++k) EXPECT_NEAR(parsed[k], p.pose[k], kPrintTol) << "frame " << p.frame_id;
    ASSERT_EQ(frame->labeled_markers.size(), p.labeled.size());
    for (std::size_t k = 0; k < p.labeled.size(); ++k) {
      EXPECT_EQ(frame->labeled_markers[k].model_id(), p.labeled[k].first);
      EXPECT_EQ(frame->labeled_markers[k].marker_id(), p.labeled[k].second);
    }
  }

  EXPECT_EQ(compared, printed.size());
}

}  // namespace
}  // namespace flock::natnet
