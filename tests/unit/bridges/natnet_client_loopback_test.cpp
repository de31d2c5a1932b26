// NatNetClient against a fake Motive on loopback: CONNECT, SERVERINFO, frames in unicast and
// multicast, KEEPALIVE, and datagrams from a foreign address dropped. Real packets as payloads.

#include "flock/natnet/natnet_client.hpp"
#include "natnet_test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace flock::natnet {
namespace {

constexpr std::uint32_t kLoopback = 0x7F000001;

// Two clocks. The client's: a fake one the test advances (NatNetClient takes the time as an
// argument), so when CONNECT and KEEPALIVE are due is decided by the test, not by how fast a loaded
// machine runs the loop. Steps of 1/64 s and periods of 1/16 s are exact in binary, so the counts
// below are exact. The wall clock only bounds how long a test waits for datagrams on loopback.
struct FakeClock {
  double t = 1000.0;
  double advance(double dt) { return t += dt; }
};
constexpr double kStepS = 1.0 / 64;
constexpr double kPeriodS = 1.0 / 16;

double wall_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

/// Polls `pred` (which may poll the client and pump the fake Motive) for up to 5 s of wall clock.
template <class Pred>
bool within_5_s(Pred pred) {
  for (const double end = wall_s() + 5.0; wall_s() < end;) {
    if (pred()) return true;
  }
  return pred();
}

std::uint16_t message_id(std::span<const std::byte> d) {
  return static_cast<std::uint16_t>(std::to_integer<unsigned>(d[0]) | (std::to_integer<unsigned>(d[1]) << 8U));
}

/// Fake Motive command port on 127.0.0.1.
class FakeMotive {
 public:
  FakeMotive() : sock_(udp::UdpSocket::open(udp::Endpoint{kLoopback, 0}).value()) {}

  /// Receives everything pending; answers CONNECT with the real SERVERINFO.
  void pump() {
    std::vector<std::byte> buf(kReceiveBufferBytes);
    while (true) {
      auto got = sock_.receive(buf, 0).value();
      if (!got) return;
      const std::span<const std::byte> d(buf.data(), got->bytes);
      received_ids.push_back(message_id(d));
      client = got->from;
      if (message_id(d) == 0) {
        connect_bytes = got->bytes;
        if (answer_connect) (void)sock_.send_to(test::read_file("serverinfo_packet_v3.bin"), got->from);
      }
    }
  }
  void send_frame() { (void)sock_.send_to(test::read_file("mocapframe_packet_v3.bin"), client); }
  [[nodiscard]] std::uint16_t port() const { return sock_.local_endpoint().port; }
  [[nodiscard]] std::size_t count(std::uint16_t id) const {
    return static_cast<std::size_t>(std::count(received_ids.begin(), received_ids.end(), id));
  }

  bool answer_connect = true;
  std::vector<std::uint16_t> received_ids;
  std::size_t connect_bytes = 0;
  udp::Endpoint client;

 private:
  udp::UdpSocket sock_;
};

NatNetClientConfig unicast_config(std::uint16_t server_port) {
  NatNetClientConfig c;
  c.server_ip = "127.0.0.1";
  c.local_ip = "127.0.0.1";
  c.command_port = server_port;
  c.unicast = true;
  c.connect_retry_s = kPeriodS;
  c.keepalive_period_s = kPeriodS;
  return c;
}

TEST(NatNetClientLoopback, UnicastConnectsReadsServerInfoThenFrames) {
  FakeMotive motive;
  auto sut = NatNetClient::create(unicast_config(motive.port())).value();
  FakeClock clock;
  std::vector<FrameOfData> frames;

  EXPECT_TRUE(within_5_s([&] {
    auto polled = sut.poll(clock.advance(kStepS), 5).value();
    for (auto& f : polled.frames) frames.push_back(std::move(f));
    motive.pump();
    if (sut.server_info()) motive.send_frame();
    return frames.size() >= 3;
  }));

  EXPECT_EQ(motive.connect_bytes, 268U);
  ASSERT_TRUE(sut.server_info().has_value());
  EXPECT_EQ(sut.decoder().version(), (Version{3, 0, 0, 0}));
  ASSERT_GE(frames.size(), 3U);
  EXPECT_EQ(frames[0].frame_number, 162734);
  EXPECT_EQ(frames[0].rigid_bodies.at(0).id, 2);
  EXPECT_EQ(sut.decoder().stats().rejected_total(), 0U);
}

TEST(NatNetClientLoopback, UnicastSendsKeepAlivesAfterConnecting) {
  FakeMotive motive;
  auto sut = NatNetClient::create(unicast_config(motive.port())).value();
  FakeClock clock;

  // The clock stands still until SERVERINFO is back: one CONNECT, however long that takes.
  ASSERT_TRUE(within_5_s([&] {
    (void)sut.poll(clock.t, 5).value();
    motive.pump();
    return sut.server_info().has_value();
  })) << "no SERVERINFO";
  // Then 0.5 s of client time in steps of 1/64 s: KEEPALIVE at +0, +1/16, ..., +8/16 s = 9 of
  // them (hand count), and no CONNECT (it would be due every 1/16 s without SERVERINFO).
  for (int k = 0; k <= 32; ++k) {
    (void)sut.poll(clock.t, 0).value();
    motive.pump();
    clock.advance(kStepS);
  }
  EXPECT_TRUE(within_5_s([&] {
    motive.pump();
    return motive.count(10) >= 9;
  }));

  EXPECT_EQ(sut.stats().keepalives_sent, 9U);
  EXPECT_EQ(motive.count(10), 9U) << "KEEPALIVE every 1/16 s for 0.5 s";
  EXPECT_EQ(sut.stats().connects_sent, 1U);
  EXPECT_EQ(motive.count(0), 1U) << "one CONNECT once SERVERINFO came back";
}

TEST(NatNetClientLoopback, ConnectIsRetriedWhileTheServerIsSilent) {
  FakeMotive motive;
  motive.answer_connect = false;
  auto sut = NatNetClient::create(unicast_config(motive.port())).value();
  FakeClock clock;

  // 0.25 s of client time in steps of 1/64 s: CONNECT at +0, +1/16, ..., +4/16 s = 5 (hand count).
  for (int k = 0; k <= 16; ++k) {
    (void)sut.poll(clock.t, 0).value();
    motive.pump();
    clock.advance(kStepS);
  }
  EXPECT_TRUE(within_5_s([&] {
    motive.pump();
    return motive.count(0) >= 5;
  }));

  EXPECT_EQ(sut.stats().connects_sent, 5U);
  EXPECT_EQ(motive.count(0), 5U);
  EXPECT_EQ(motive.count(10), 0U) << "no KEEPALIVE before SERVERINFO";
  EXPECT_FALSE(sut.server_info().has_value());
}

TEST(NatNetClientLoopback, DatagramsFromAForeignAddressAreDropped) {
  FakeMotive motive;
  auto sut = NatNetClient::create(unicast_config(motive.port())).value();
  auto stranger = udp::UdpSocket::open(udp::Endpoint{0x7F000005, 0}).value();
  FakeClock clock;
  std::size_t frames = 0;

  // A stranger answers in the fake Motive's place until the client has dropped 10 of its datagrams.
  EXPECT_TRUE(within_5_s([&] {
    auto polled = sut.poll(clock.advance(kStepS), 5).value();
    frames += polled.frames.size();
    motive.pump();
    if (motive.client.port != 0) {
      (void)stranger.send_to(test::read_file("serverinfo_packet_v3.bin"), motive.client);
      (void)stranger.send_to(test::read_file("mocapframe_packet_v3.bin"), motive.client);
    }
    return sut.stats().foreign_datagrams >= 10;
  }));

  EXPECT_EQ(frames, 0U) << "the fake Motive never sent a frame";
  EXPECT_GE(sut.stats().foreign_datagrams, 10U);
  EXPECT_EQ(sut.stats().last_foreign_source.address, 0x7F000005U);
}

TEST(NatNetClientLoopback, VersionOverrideParsesFramesWithoutServerInfo) {
  FakeMotive motive;
  motive.answer_connect = false;
  auto config = unicast_config(motive.port());
  config.version_override = Version{3, 0, 0, 0};
  auto sut = NatNetClient::create(config).value();
  FakeClock clock;
  std::size_t frames = 0;

  EXPECT_TRUE(within_5_s([&] {
    frames += sut.poll(clock.advance(kStepS), 5).value().frames.size();
    motive.pump();
    if (motive.client.port != 0) motive.send_frame();
    return frames >= 1;
  }));

  EXPECT_GE(frames, 1U);
  EXPECT_FALSE(sut.server_info().has_value());
}

TEST(NatNetClientLoopback, MulticastFramesArriveOnTheJoinedGroup) {
  // A free port for the data stream.
  std::uint16_t data_port = 0;
  {
    auto probe = udp::UdpSocket::open(udp::Endpoint{0, 0}).value();
    data_port = probe.local_endpoint().port;
  }
  FakeMotive motive;
  NatNetClientConfig config = unicast_config(motive.port());
  config.unicast = false;
  config.data_port = data_port;
  auto created = NatNetClient::create(config);
  if (!created && created.error().code == udp::SocketErrorCode::join) {
    GTEST_SKIP() << "no multicast on loopback here: " << created.error().message;
  }
  ASSERT_TRUE(created.has_value()) << created.error().message;
  auto sender = udp::UdpSocket::open(udp::Endpoint{kLoopback, 0}).value();
  ASSERT_TRUE(sender.set_multicast_sender(kLoopback, true).has_value());
  const udp::Endpoint group{udp::parse_ipv4("239.255.42.99").value(), data_port};
  FakeClock clock;
  std::size_t frames = 0;

  EXPECT_TRUE(within_5_s([&] {
    frames += created->poll(clock.advance(kStepS), 5).value().frames.size();
    motive.pump();
    // Multicast frames come from the server's address (127.0.0.1 here), like Motive's port 1511.
    if (created->server_info()) (void)sender.send_to(test::read_file("mocapframe_packet_v3.bin"), group);
    return frames >= 2;
  }));

  EXPECT_GE(frames, 2U);
}

}  // namespace
}  // namespace flock::natnet
