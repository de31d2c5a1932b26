// Both bridge executables on loopback DDS with fake hardware: flock-mocap-bridge turns a fake
// Motive's real NatNet 3.0 frames into ENU pose samples, and flock-tello-bridge turns DDS
// mission/velocity commands into Tello SDK commands for a fake Tello and its state into
// vehicle status. Each test runs the real binary as a child process on its own DDS domain.

#include "flock/common/app/clock.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/natnet/parser.hpp"
#include "flock/udp/udp_socket.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <csignal>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace flock {
namespace {

namespace fdds = eprosima::fastdds::dds;

constexpr std::uint32_t kLoopback = 0x7F000001;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A domain of 150..232 (the last with Fast DDS's default port mapping) per process, moved by
// FLOCK_TEST_DOMAIN_SHIFT as every DDS test is, and a swarm name of its own: two runs that land on
// one domain still never hear each other.
int test_domain() {
  const char* shift = std::getenv("FLOCK_TEST_DOMAIN_SHIFT");
  const int s = shift != nullptr ? std::atoi(shift) : 0;
  return 150 + (s + static_cast<int>(::getpid() % 40)) % 83;
}
std::string test_swarm() { return "bridges-test-" + std::to_string(::getpid()); }

std::vector<std::byte> read_testdata(const std::string& name) {
  const char* env = std::getenv("FLOCK_TESTDATA_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : FLOCK_NATNET_TESTDATA_DIR;
  std::ifstream in(dir + "/" + name, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(c.size());
  std::memcpy(out.data(), c.data(), c.size());
  return out;
}

/// A child process, stopped with SIGTERM (then SIGKILL) when it goes out of scope.
class Child {
 public:
  explicit Child(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  [[nodiscard]] bool started() const { return pid_ > 0; }
  /// SIGKILL (no shutdown at all, as a crash), and reaped.
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  /// SIGTERM, wait up to 5 s, then SIGKILL. Returns the exit status (or -1).
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 500; ++i) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        return status_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

std::unique_ptr<dds::Participant> participant(const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = test_domain();
  o.swarm = test_swarm();
  o.node_name = name;
  auto p = dds::Participant::create(o);
  if (!p) ADD_FAILURE() << p.error().message;
  return p ? std::move(*p) : nullptr;
}

std::vector<std::string> common_flags() {
  return {"--domain", std::to_string(test_domain()), "--swarm", test_swarm(), "--log-level", "warn"};
}

// The capture as frame k of a live stream: Motive advances the frame number and the timestamp
// every frame, and the bridge drops a frame that repeats them (a frozen stream). Both fields are
// patched in place; the timestamp is found by its bytes, as parsed from the capture.
std::vector<std::byte> live_frame(const std::vector<std::byte>& capture, const std::vector<std::byte>& server_info,
                                  int k) {
  const auto info = natnet::parse_server_info(server_info);
  EXPECT_TRUE(info.has_value());
  const auto parsed = natnet::parse_frame_of_data(capture, info->natnet_version);
  EXPECT_TRUE(parsed.has_value());
  std::vector<std::byte> out = capture;
  const std::int32_t number = parsed->frame_number + k;
  std::memcpy(out.data() + 4, &number, sizeof number);  // after the 4-byte message header
  const double t = parsed->timestamp_s;
  const double t_k = t + k / 120.0;
  const auto* tb = reinterpret_cast<const std::byte*>(&t);
  const auto at = std::search(out.begin() + 8, out.end(), tb, tb + sizeof t);
  EXPECT_NE(at, out.end()) << "timestamp not found in the capture";
  if (at != out.end()) std::memcpy(&*at, &t_k, sizeof t_k);
  return out;
}

TEST(BridgesDds, MocapBridgePublishesEnuPosesFromNatNetFrames) {
  auto motive = udp::UdpSocket::open(udp::Endpoint{kLoopback, 0}).value();
  auto sut_args = std::vector<std::string>{FLOCK_MOCAP_BRIDGE_EXE, "--server-ip", "127.0.0.1", "--local-ip", "127.0.0.1",
                                           "--command-port", std::to_string(motive.local_endpoint().port),
                                           "--unicast", "--body", "2:3",
                                           // One real frame replayed: its body never moves, which the
                                           // bridge would report as frozen after 0.25 s (0 = off).
                                           "--frozen-body-s", "0"};
  for (auto& f : common_flags()) sut_args.push_back(f);
  auto dds = participant("bridges-test-mocap");
  ASSERT_TRUE(dds);
  std::mutex mutex;
  std::vector<msg::MocapPose> poses;
  dds::ReaderCallbacks<msg::MocapPose> cb;
  cb.on_sample = [&](const msg::MocapPose& p, const auto&) {
    std::lock_guard lock(mutex);
    poses.push_back(p);
  };
  auto reader = dds->make_reader<msg::MocapPose>(cb);
  ASSERT_TRUE(reader.has_value());
  const auto server_info = read_testdata("serverinfo_packet_v3.bin");
  const auto frame = read_testdata("mocapframe_packet_v3.bin");

  Child sut(sut_args);
  ASSERT_TRUE(sut.started());
  std::optional<udp::Endpoint> client;
  std::vector<std::byte> buf(2048);
  int sent = 0;
  const double end = now_s() + 15.0;
  while (now_s() < end) {
    while (auto got = motive.receive(buf, 5).value()) {
      if (std::to_integer<int>(buf[0]) == 0) (void)motive.send_to(server_info, got->from);
      client = got->from;
    }
    if (client) (void)motive.send_to(live_frame(frame, server_info, sent++), *client);
    std::lock_guard lock(mutex);
    if (poses.size() >= 5) break;
  }

  std::lock_guard lock(mutex);
  ASSERT_GE(poses.size(), 5U);
  const msg::MocapPose& p = poses.back();
  EXPECT_EQ(p.id(), 3U);
  EXPECT_TRUE(p.tracking_valid());
  // protocols.md rigid body 2, Y-up (0.1744466, 1.4471314, -0.7343040) -> ENU (x, -z, y).
  EXPECT_NEAR(p.position_enu_m().x(), 0.1744466, 1e-6);
  EXPECT_NEAR(p.position_enu_m().y(), 0.7343040, 1e-6);
  EXPECT_NEAR(p.position_enu_m().z(), 1.4471314, 1e-6);
  // Quaternion (-0.05459423, 0.5099482, 0.04370357, -0.8573577) -> (qx, -qz, qy, qw), unit norm.
  EXPECT_NEAR(p.orientation().x(), -0.05459423, 1e-5);
  EXPECT_NEAR(p.orientation().y(), -0.04370357, 1e-5);
  EXPECT_NEAR(p.orientation().z(), 0.5099482, 1e-5);
  EXPECT_NEAR(p.orientation().w(), -0.8573577, 1e-5);
}

/// Fake Tello on 127.0.0.2: answers every replied command with "ok", records everything.
class FakeTello {
 public:
  FakeTello() : sock_(udp::UdpSocket::open(udp::Endpoint{0x7F000002, 0}).value()) {}
  void pump() {
    std::vector<std::byte> buf(2048);
    while (auto got = sock_.receive(buf, 2).value()) {
      const std::string text(reinterpret_cast<const char*>(buf.data()), got->bytes);
      std::lock_guard lock(mutex_);
      heard_.push_back(text);
      bridge_ = got->from;
      if (!text.starts_with("rc ")) (void)sock_.send_to("ok\r\n", got->from);
    }
  }
  void send_state(std::string_view text, std::uint16_t port) {
    (void)sock_.send_to(text, udp::Endpoint{kLoopback, port});
  }
  [[nodiscard]] std::vector<std::string> heard() {
    std::lock_guard lock(mutex_);
    return heard_;
  }
  /// Whether `text` was heard at index `from` (of heard()) or later.
  [[nodiscard]] bool has(std::string_view text, std::size_t from = 0) {
    const auto h = heard();
    return from < h.size() && std::find(h.begin() + static_cast<std::ptrdiff_t>(from), h.end(), text) != h.end();
  }
  /// Whether `then` was heard after the first `first`.
  [[nodiscard]] bool has_after(std::string_view first, std::string_view then) {
    const auto h = heard();
    const auto f = std::find(h.begin(), h.end(), first);
    return f != h.end() && std::find(f, h.end(), then) != h.end();
  }
  [[nodiscard]] std::size_t count() {
    std::lock_guard lock(mutex_);
    return heard_.size();
  }
  [[nodiscard]] std::uint16_t port() const { return sock_.local_endpoint().port; }

 private:
  udp::UdpSocket sock_;
  std::mutex mutex_;
  std::vector<std::string> heard_;
  udp::Endpoint bridge_;
};

TEST(BridgesDds, TelloBridgeFliesCommandsAndReportsStatus) {
  FakeTello tello;
  std::uint16_t state_port = 0;
  {
    auto probe = udp::UdpSocket::open(udp::Endpoint{kLoopback, 0}).value();
    state_port = probe.local_endpoint().port;
  }
  auto sut_args = std::vector<std::string>{FLOCK_TELLO_BRIDGE_EXE, "--drone", "2=127.0.0.2", "--tello-port",
                                           std::to_string(tello.port()), "--state-port", std::to_string(state_port),
                                           "--local-ip", "127.0.0.1", "--speed-cm-s", "50", "--land-after-s", "1.0"};
  for (auto& f : common_flags()) sut_args.push_back(f);
  auto dds = participant("bridges-test-tello");
  ASSERT_TRUE(dds);
  auto mission = dds->make_writer<msg::MissionCommand>().value();
  auto pose = dds->make_writer<msg::MocapPose>().value();
  // The bridge's reader requests a deadline of 3 control periods; the writer must offer less.
  auto velocity = dds->make_writer<msg::VelocityCommand>(dds::with_deadline(0.1)).value();
  std::atomic<double> battery{-2.0};
  dds::ReaderCallbacks<msg::VehicleStatus> cb;
  cb.on_sample = [&](const msg::VehicleStatus& s, const auto&) {
    if (s.id() == 2) battery = s.battery_pct();
  };
  auto status = dds->make_reader<msg::VehicleStatus>(cb);
  ASSERT_TRUE(status.has_value());

  Child sut(sut_args);
  ASSERT_TRUE(sut.started());
  std::atomic<bool> done{false};
  std::jthread fake([&] {
    while (!done) {
      tello.pump();
      tello.send_state("pitch:0;roll:0;yaw:90;h:100;bat:83;\r\n", state_port);
    }
  });
  struct StopFake {
    std::atomic<bool>& done;
    ~StopFake() { done = true; }
  } stop_fake{done};
  msg::MissionCommand takeoff;
  takeoff.target_id(2);
  takeoff.kind(msg::MISSION_TAKEOFF);
  msg::MocapPose p;
  p.id(2);
  p.tracking_valid(true);
  p.position_enu_m().z(1.0);
  p.orientation().z(std::sqrt(0.5));  // yaw 90°: facing north
  p.orientation().w(std::sqrt(0.5));
  msg::VelocityCommand v;
  v.id(2);
  v.mode(msg::MODE_FLOCKING);
  v.velocity_enu_mps().x(0.25);  // east = the drone's right; 25 of 50 cm/s = 50 %

  bool took_off = false;
  const double end = now_s() + 20.0;
  double next_takeoff_s = 0.0;
  // The mission reader is volatile: a TAKEOFF written before the bridge matched is not replayed,
  // so it is re-sent until the drone hears it, and the velocity commands flow until rc follows
  // after the takeoff (the bridge hovers the drone as it takes off).
  while (now_s() < end && !(took_off && tello.has_after("takeoff", "rc 50 0 0 0"))) {
    if (!took_off && now_s() >= next_takeoff_s) {
      // A re-sent mission is a new one: the next seq of this writer (a repeated seq is a duplicate).
      takeoff.seq(takeoff.seq() + 1);
      takeoff.stamp_ns(app::wall_now_ns());
      (void)mission.write(takeoff);
      next_takeoff_s = now_s() + 1.0;
    }
    took_off = took_off || tello.has("takeoff");
    (void)pose.write(p);
    (void)velocity.write(v);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(took_off) << "no takeoff within 20 s";
  ASSERT_TRUE(tello.has_after("takeoff", "rc 50 0 0 0")) << "no rc 50 0 0 0 after the takeoff within 20 s";
  // From here on no velocity command: what the drone hears from heard()[stalled_at] on is the
  // bridge's reaction to the silence.
  const std::size_t stalled_at = tello.count();
  const double silent_from = now_s();
  while (now_s() < silent_from + 3.0 && !tello.has("land")) {
    (void)pose.write(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  done = true;
  fake.join();

  const auto heard = tello.heard();
  ASSERT_GE(heard.size(), 3U);
  EXPECT_EQ(heard[0], "command") << "the first datagram a drone hears (Tello SDK 2.0: SDK mode)";
  EXPECT_EQ(heard[1], "rc 0 0 0 0") << "a (re)started bridge hovers every drone once SDK mode is acknowledged";
  EXPECT_EQ(heard[2], "speed 50");
  ASSERT_NE(std::find(heard.begin(), heard.end(), "takeoff"), heard.end());
  // The hover rc is sent after the handshake and at the takeoff too, so only what came after the commands
  // stopped counts: the drone flew a non-zero rc when they stopped, then heard the hover rc, then
  // `land`.
  ASSERT_LE(stalled_at, heard.size());
  const auto stall = heard.begin() + static_cast<std::ptrdiff_t>(stalled_at);
  const auto is_rc = [](const std::string& t) { return t.starts_with("rc "); };
  const auto last_rc = std::find_if(std::make_reverse_iterator(stall), heard.rend(), is_rc);
  ASSERT_NE(last_rc, heard.rend()) << "no rc before the commands stopped";
  EXPECT_EQ(*last_rc, "rc 50 0 0 0") << "the drone flew the command when the commands stopped";
  const auto hover = std::find(stall, heard.end(), "rc 0 0 0 0");
  const auto land = std::find(stall, heard.end(), "land");
  EXPECT_NE(hover, heard.end()) << "watchdog hover after the commands stopped";
  EXPECT_NE(land, heard.end()) << "watchdog land 1 s after the commands stopped";
  EXPECT_LT(hover, land) << "the hover comes before the land";
  EXPECT_DOUBLE_EQ(battery.load(), 83.0);
  EXPECT_EQ(sut.stop(), 0);
}

}  // namespace
}  // namespace flock

namespace flock {
namespace {

TEST(BridgesDds, RestartedTelloBridgeDoesNotReplayAStaleTakeoff) {
  // The mission topic is reliable and transient-local, and the writer below stays alive: its
  // TAKEOFF, flown by a first bridge, is still in its history when a restarted bridge's mission
  // reader matches. A reader that asked for history would get it at once; the bridge reads
  // missions without history, so the restarted bridge must not make the drone take off again.
  // Evidence that it could have: its mission reader matched this writer (the writer's matched
  // count went up), it shook hands with the drone and flew rc, and a new TAKEOFF from the same
  // writer does reach the drone.
  FakeTello tello;
  std::uint16_t state_port = 0;
  {
    auto probe = udp::UdpSocket::open(udp::Endpoint{kLoopback, 0}).value();
    state_port = probe.local_endpoint().port;
  }
  auto dds = participant("bridges-test-stale");
  ASSERT_TRUE(dds);
  auto mission = dds->make_writer<msg::MissionCommand>().value();
  auto matched = [&] { return mission.matched_status(); };
  auto sut_args = std::vector<std::string>{FLOCK_TELLO_BRIDGE_EXE, "--drone", "2=127.0.0.2", "--tello-port",
                                           std::to_string(tello.port()), "--state-port", std::to_string(state_port),
                                           "--local-ip", "127.0.0.1"};
  for (auto& f : common_flags()) sut_args.push_back(f);
  std::atomic<bool> done{false};
  std::jthread fake([&] {
    while (!done) tello.pump();
  });
  struct StopFake {
    std::atomic<bool>& done;
    ~StopFake() { done = true; }
  } stop_fake{done};
  // until(PRED, S): polls PRED every 10 ms for up to S seconds (a loaded machine gets them all).
  const auto until = [](auto pred, double s) {
    for (const double end = now_s() + s; !pred() && now_s() < end;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return pred();
  };
  msg::MissionCommand takeoff;
  takeoff.target_id(0);
  takeoff.kind(msg::MISSION_TAKEOFF);

  {  // The first bridge takes off on the writer's TAKEOFF, then dies without a word.
    Child first(sut_args);
    ASSERT_TRUE(first.started());
    ASSERT_TRUE(until([&] { return matched().current_count >= 1; }, 20.0)) << "the first bridge's mission reader never matched";
    takeoff.seq(1);
    takeoff.stamp_ns(app::wall_now_ns());
    ASSERT_TRUE(mission.write(takeoff));
    ASSERT_TRUE(until([&] { return tello.has("takeoff"); }, 10.0)) << "the first bridge did not fly the TAKEOFF";
    first.kill_now();
  }

  const int readers_before = matched().total_count;
  const std::size_t restarted_at = tello.count();
  Child sut(sut_args);
  ASSERT_TRUE(sut.started());
  ASSERT_TRUE(until([&] { return matched().total_count > readers_before; }, 20.0))
      << "the restarted bridge's mission reader never matched the writer that holds the old TAKEOFF";
  ASSERT_TRUE(until([&] { return tello.has("command", restarted_at); }, 10.0)) << "the restarted bridge never shook hands";
  const auto rc_after_handshake = [&] {
    const auto h = tello.heard();
    const auto hs = std::find(h.begin() + static_cast<std::ptrdiff_t>(restarted_at), h.end(), "command");
    return hs != h.end() && std::any_of(hs, h.end(), [](const std::string& t) { return t.starts_with("rc "); });
  };
  ASSERT_TRUE(until(rc_after_handshake, 10.0)) << "the restarted bridge sent no rc after its handshake";
  // A reader with history gets it when it matches; 2 s more is ample for it to reach the drone.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_FALSE(tello.has("takeoff", restarted_at)) << "the restarted bridge replayed the old TAKEOFF";

  // The same writer's next TAKEOFF is flown: the restarted bridge's mission path was live.
  takeoff.seq(2);
  takeoff.stamp_ns(app::wall_now_ns());
  ASSERT_TRUE(mission.write(takeoff));
  EXPECT_TRUE(until([&] { return tello.has("takeoff", restarted_at); }, 10.0))
      << "the restarted bridge did not fly a new TAKEOFF either: the check above proves nothing";
  done = true;
}

}  // namespace
}  // namespace flock
