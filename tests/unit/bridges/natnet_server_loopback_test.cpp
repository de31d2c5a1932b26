// NatNetServer (the emulated Motive) against NatNetClient on loopback: a 4.1 stream in unicast
// and multicast, the version taken from SERVERINFO, MODELDEF on request and the ENU pose.

#include "flock/natnet/body_map.hpp"
#include "flock/natnet/commands.hpp"
#include "flock/natnet/natnet_client.hpp"
#include "flock/natnet/natnet_server.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace flock::natnet {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

FrameOfData frame_with_body(std::int32_t number) {
  FrameOfData f;
  f.frame_number = number;
  RigidBody rb;
  rb.id = 7;
  rb.position_m = position_from_enu(Vec3d{1.0, 2.0, 0.5}, UpAxis::y);
  rb.orientation = orientation_from_enu(Quatd{0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)}, UpAxis::y);
  rb.tracking_valid = true;
  f.rigid_bodies = {rb};
  f.precision_timestamp = PrecisionTimestamp{100, 200};
  return f;
}

std::uint16_t free_port() {
  auto probe = udp::UdpSocket::open(udp::Endpoint{0, 0}).value();
  return probe.local_endpoint().port;
}

std::vector<FrameOfData> stream(NatNetServer& server, NatNetClient& client, std::size_t wanted) {
  std::vector<FrameOfData> frames;
  const double end = now_s() + 2.0;
  std::int32_t number = 0;
  while (now_s() < end && frames.size() < wanted) {
    auto polled = client.poll(now_s(), 2);
    EXPECT_TRUE(polled.has_value());
    if (polled) {
      for (auto& f : polled->frames) frames.push_back(std::move(f));
    }
    EXPECT_TRUE(server.poll(now_s(), 1).has_value());
    if (client.server_info()) (void)server.send_frame(frame_with_body(++number), now_s());
  }
  return frames;
}

TEST(NatNetServerLoopback, UnicastV41StreamReachesTheClientAsEnuPoses) {
  NatNetServerConfig sc;
  sc.command_port = 0;
  sc.unicast = true;
  auto server = NatNetServer::create(sc).value();
  NatNetClientConfig cc;
  cc.local_ip = "127.0.0.1";
  cc.command_port = server.command_endpoint().port;
  cc.unicast = true;
  auto client = NatNetClient::create(cc).value();
  BodyMap map;
  ASSERT_TRUE(map.add({7, 4}).has_value());

  const auto frames = stream(server, client, 3);

  ASSERT_GE(frames.size(), 3U);
  EXPECT_EQ(client.decoder().version(), (Version{4, 1, 0, 0}));
  EXPECT_TRUE(frames[0].section_sizes.has_value());
  EXPECT_EQ(frames[0].precision_timestamp->fraction, 200U);
  const auto poses = extract_poses(frames[0], map, UpAxis::y);
  ASSERT_EQ(poses.poses.size(), 1U);
  EXPECT_EQ(poses.poses[0].vehicle_id, 4);
  EXPECT_NEAR(poses.poses[0].position_enu_m.x, 1.0, 1e-6);
  EXPECT_NEAR(poses.poses[0].position_enu_m.y, 2.0, 1e-6);
  EXPECT_NEAR(poses.poses[0].position_enu_m.z, 0.5, 1e-6);
  EXPECT_NEAR(yaw_enu_rad(poses.poses[0].orientation_enu), std::acos(-1.0) / 2.0, 1e-6);
  EXPECT_EQ(server.client_count(now_s()), 1U);
  EXPECT_EQ(client.decoder().stats().rejected_total(), 0U);
}

TEST(NatNetServerLoopback, MulticastV30StreamReachesTheClient) {
  NatNetServerConfig sc;
  sc.command_port = 0;
  sc.data_port = free_port();
  sc.version = Version{3, 0, 0, 0};
  auto server = NatNetServer::create(sc).value();
  NatNetClientConfig cc;
  cc.local_ip = "127.0.0.1";
  cc.command_port = server.command_endpoint().port;
  cc.data_port = sc.data_port;
  auto client = NatNetClient::create(cc);
  if (!client && client.error().code == udp::SocketErrorCode::join) GTEST_SKIP() << client.error().message;
  ASSERT_TRUE(client.has_value());

  const auto frames = stream(server, *client, 3);

  ASSERT_GE(frames.size(), 3U);
  EXPECT_EQ(client->decoder().version(), (Version{3, 0, 0, 0}));
  EXPECT_FALSE(frames[0].precision_timestamp.has_value());
}

TEST(NatNetServerLoopback, RequestModelDefIsAnsweredWithTheRigidBodies) {
  NatNetServerConfig sc;
  sc.command_port = 0;
  sc.rigid_bodies = {RigidBodyDescription{"uav4", 7, -1, {}, {}}};
  auto server = NatNetServer::create(sc).value();
  auto sock = udp::UdpSocket::open(udp::Endpoint{0x7F000001, 0}).value();
  ASSERT_TRUE(sock.send_to(encode_request_model_def(), server.command_endpoint()).has_value());
  std::vector<std::byte> buf(kReceiveBufferBytes);
  std::optional<udp::Received> got;
  const double end = now_s() + 1.0;

  while (now_s() < end && !got) {
    ASSERT_TRUE(server.poll(now_s(), 2).has_value());
    got = sock.receive(buf, 2).value();
  }

  ASSERT_TRUE(got.has_value());
  const auto def = parse_model_def(std::span<const std::byte>(buf.data(), got->bytes), sc.version);
  ASSERT_TRUE(def.has_value()) << def.error().message;
  ASSERT_EQ(def->rigid_bodies.size(), 1U);
  EXPECT_EQ(def->rigid_bodies[0].name, "uav4");
  EXPECT_EQ(def->rigid_bodies[0].id, 7);
}

}  // namespace
}  // namespace flock::natnet
