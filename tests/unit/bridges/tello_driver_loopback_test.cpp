// TelloDriver against fake Tellos on loopback addresses (127.0.0.2, 127.0.0.3, same port):
// handshake order (`command` first, also with a stalled HoverWatchdog), takeoff/land waiting for
// ok, rc values for yaw 0/90/180 and the speed scale, the watchdog, keep-alive during a hold,
// error replies, and two drones kept apart.

#include "flock/tello/hover_watchdog.hpp"
#include "flock/tello/tello_driver.hpp"
#include "flock/tello/tello_emulator_endpoint.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <numbers>

namespace flock::tello {
namespace {

constexpr std::uint32_t kDriverIp = 0x7F000001;
constexpr std::uint32_t kDroneA = 0x7F000002;
constexpr std::uint32_t kDroneB = 0x7F000003;
constexpr std::string_view kStateBat83 =
    "pitch:1;roll:5;yaw:0;vgx:0;vgy:0;vgz:0;templ:43;temph:46;tof:10;h:0;bat:83;baro:150.12;time:0;"
    "agx:15.00;agy:-97.00;agz:-988.00;\r\n";
constexpr std::string_view kStateBat87 =
    "mid:-1;x:0;y:0;z:0;mpry:0,0,0;pitch:3;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:60;temph:63;tof:10;h:0;"
    "bat:87;baro:-41.28;time:0;agx:-2.00;agy:2.00;agz:-1004.00;\r\n";

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

struct Heard {
  double time_s;
  std::string text;
};

/// A fake Tello bound to ip:port. Replies "ok" after reply_delay_s unless `replies` says
/// otherwise (an empty reply means silence); never replies to rc. Replies go to the command's
/// sender (the driver's socket: a HoverWatchdog's rc comes from a socket of its own).
class FakeTello {
 public:
  FakeTello(std::uint32_t ip, std::uint16_t port) : sock_(udp::UdpSocket::open(udp::Endpoint{ip, port}).value()) {}

  void pump(double now) {
    std::vector<std::byte> buf(2048);
    while (true) {
      auto got = sock_.receive(buf, 0).value();
      if (!got) break;
      const std::string text(reinterpret_cast<const char*>(buf.data()), got->bytes);
      heard.push_back({now, text});
      if (text.starts_with("rc ")) continue;
      driver_ = got->from;
      const auto it = replies.find(text);
      const std::string reply = it == replies.end() ? "ok" : it->second;
      if (!reply.empty()) due_.push_back({now + reply_delay_s, reply});
    }
    for (auto it = due_.begin(); it != due_.end();) {
      if (it->time_s <= now) {
        (void)sock_.send_to(it->text, driver_);
        it = due_.erase(it);
      } else {
        ++it;
      }
    }
  }
  void send_state(std::string_view text, udp::Endpoint to) { (void)sock_.send_to(text, to); }
  [[nodiscard]] std::uint16_t port() const { return sock_.local_endpoint().port; }
  [[nodiscard]] std::vector<std::string> texts() const {
    std::vector<std::string> out;
    for (const auto& h : heard) out.push_back(h.text);
    return out;
  }
  [[nodiscard]] std::size_t count(std::string_view text) const {
    return static_cast<std::size_t>(std::count_if(heard.begin(), heard.end(), [&](const Heard& h) { return h.text == text; }));
  }
  [[nodiscard]] std::optional<double> first_time(std::string_view text) const {
    for (const auto& h : heard) {
      if (h.text == text) return h.time_s;
    }
    return std::nullopt;
  }

  std::map<std::string, std::string> replies;
  double reply_delay_s = 0.0;
  std::vector<Heard> heard;

 private:
  udp::UdpSocket sock_;
  udp::Endpoint driver_;
  std::vector<Heard> due_;
};

TelloLinkParams fast_link() {
  TelloLinkParams p;
  p.speed_cm_s = 50;
  p.handshake_timeout_s = 0.2;
  p.reply_timeout_s = 0.5;
  p.takeoff_timeout_s = 2.0;
  p.land_timeout_s = 2.0;
  p.min_command_interval_s = 0.02;
  p.rc_min_interval_s = 0.01;
  p.rc_resend_period_s = 0.2;
  p.hover_after_s = 0.15;
  p.land_after_s = 0.6;
  return p;
}

struct Lab {
  explicit Lab(TelloLinkParams params = fast_link(), bool two = false) {
    a = std::make_unique<FakeTello>(kDroneA, 0);
    if (two) b = std::make_unique<FakeTello>(kDroneB, a->port());
    TelloDriverConfig config;
    config.drones.push_back(DroneAddress{2, "127.0.0.2", std::nullopt});
    if (two) config.drones.push_back(DroneAddress{3, "127.0.0.3", std::nullopt});
    config.tello_port = a->port();
    config.state_port = 0;
    config.local_ip = "127.0.0.1";
    config.link = params;
    driver = std::make_unique<TelloDriver>(TelloDriver::create(config).value());
  }

  /// Runs the loop for duration_s of real time; `each` runs every iteration before the poll.
  void run(double duration_s, const std::function<void(double)>& each = {}) {
    const double end = now_s() + duration_s;
    while (now_s() < end) {
      const double t = now_s();
      if (each) each(t);
      ASSERT_TRUE(driver->poll(t, 2).has_value());
      a->pump(now_s());
      if (b) b->pump(now_s());
    }
  }
  void take_off() {
    driver->start(now_s());
    driver->request(0, Mission::takeoff, now_s());
    run(0.4, [&](double t) {
      for (int id : driver->vehicle_ids()) driver->set_rc(id, RcCommand{}, t);
    });
  }

  std::unique_ptr<FakeTello> a;
  std::unique_ptr<FakeTello> b;
  std::unique_ptr<TelloDriver> driver;
};

TEST(TelloDriverLoopback, HandshakeComesFirst) {
  Lab lab;
  lab.driver->request(2, Mission::takeoff, now_s());
  lab.driver->set_rc(2, RcCommand{0, 20, 0, 0}, now_s());

  lab.driver->start(now_s());
  lab.run(0.3);

  const auto heard = lab.a->texts();
  ASSERT_GE(heard.size(), 4U);
  EXPECT_EQ(heard[0], "command");
  EXPECT_EQ(heard[1], "rc 0 0 0 0");
  EXPECT_EQ(heard[2], "speed 50");
  EXPECT_EQ(heard[3], "takeoff");
}

TEST(TelloDriverLoopback, AFreshBridgeSendsOnlyCommandUntilItIsAnsweredEvenWithItsLoopStalled) {
  // A fresh bridge: the driver shakes hands, and its HoverWatchdog runs without a feed (a loop
  // that stalls at once), while the drone leaves `command` unanswered. The watchdog fires but the
  // drone is not in SDK mode: it hears `command` and nothing else. Once it answers, the bridge arms
  // the watchdog for it (as TelloBridgeNode does, from command_acknowledged) and hovers follow.
  TelloLinkParams params = fast_link();
  params.handshake_backoff_s = 0.2;  // the handshake keeps trying within the test's second
  Lab lab(params);
  lab.a->replies["command"] = "";  // silent
  const udp::Endpoint drone = lab.driver->status(2)->endpoint;
  HoverWatchdogConfig wd_config{{drone}, "127.0.0.1", 0.05, 0.05};
  wd_config.guardian = false;
  auto watchdog = HoverWatchdog::create(wd_config).value();
  const auto arm_acknowledged = [&](double) {
    if (lab.driver->status(2)->command_acknowledged) watchdog->arm(drone);
  };
  lab.driver->request(2, Mission::takeoff, now_s());
  lab.driver->set_rc(2, RcCommand{0, 20, 0, 0}, now_s());

  lab.driver->start(now_s());
  watchdog->start();  // never fed
  lab.run(0.8, arm_acknowledged);
  const auto unanswered = lab.a->texts();
  const auto stalls_unanswered = watchdog->stalls();
  const auto hovers_unanswered = watchdog->hovers_sent();
  lab.a->replies.erase("command");
  lab.run(0.5, arm_acknowledged);

  ASSERT_FALSE(unanswered.empty());
  for (const auto& text : unanswered) EXPECT_EQ(text, "command") << "sent before `command` was answered";
  EXPECT_GE(stalls_unanswered, 1U) << "the watchdog saw the stall";
  EXPECT_EQ(hovers_unanswered, 0U);
  EXPECT_TRUE(lab.driver->status(2)->command_acknowledged);
  EXPECT_TRUE(watchdog->armed(drone));
  EXPECT_GE(watchdog->hovers_sent(), 1U) << "an armed drone is hovered on a stall";
  const auto heard = lab.a->texts();
  ASSERT_GT(heard.size(), unanswered.size() + 1);
  EXPECT_EQ(heard[0], "command");
  EXPECT_EQ(heard[unanswered.size()], "command") << "the attempt the drone answers";
  EXPECT_EQ(heard[unanswered.size() + 1], "rc 0 0 0 0");
}

TEST(TelloDriverLoopback, TakeoffAndLandWaitForOk) {
  Lab lab;
  lab.a->replies["takeoff"] = "ok";
  lab.driver->start(now_s());
  lab.run(0.2);
  lab.a->reply_delay_s = 0.3;
  const auto keep_commanding = [&](double t) { lab.driver->set_rc(2, RcCommand{0, 10, 0, 0}, t); };

  lab.driver->request(2, Mission::takeoff, now_s());
  lab.run(0.6, keep_commanding);
  lab.driver->request(2, Mission::land, now_s());
  lab.run(0.6, keep_commanding);

  const auto takeoff_s = lab.a->first_time("takeoff");
  const auto land_s = lab.a->first_time("land");
  ASSERT_TRUE(takeoff_s && land_s);
  for (const auto& h : lab.a->heard) {
    if (h.time_s > *takeoff_s && h.time_s < *takeoff_s + 0.3 - 0.01) ADD_FAILURE() << "sent before ok: " << h.text;
    if (h.time_s > *land_s) ADD_FAILURE() << "sent after land: " << h.text;
  }
  EXPECT_GE(lab.a->count("rc 0 10 0 0"), 1U) << "rc flows once takeoff is ok";
  EXPECT_EQ(lab.driver->status(2)->flight, FlightState::landed);
}

TEST(TelloDriverLoopback, RcValuesForYaw0_90_180AtSpeed50) {
  Lab lab;
  lab.take_off();
  ASSERT_EQ(lab.driver->status(2)->flight, FlightState::flying);
  const WorldVelocity east{0.25, 0.0, 0.0, 0.0};  // 25 cm/s of a 50 cm/s scale = 50 %
  const WorldVelocity north_up{0.0, 0.1, 0.05, 0.0};

  lab.driver->set_velocity(2, east, 0.0, now_s());
  lab.run(0.05);
  lab.driver->set_velocity(2, east, std::numbers::pi / 2.0, now_s());
  lab.run(0.05);
  lab.driver->set_velocity(2, east, std::numbers::pi, now_s());
  lab.run(0.05);
  lab.driver->set_velocity(2, north_up, std::numbers::pi, now_s());
  lab.run(0.05);

  std::vector<std::string> rc;
  for (const auto& t : lab.a->texts()) {
    if (t.starts_with("rc ") && t != "rc 0 0 0 0") rc.push_back(t);
  }
  EXPECT_EQ(rc, (std::vector<std::string>{"rc 0 50 0 0", "rc 50 0 0 0", "rc 0 -50 0 0", "rc 20 0 10 0"}));
}

TEST(TelloDriverLoopback, WatchdogHoversThenLands) {
  Lab lab;
  lab.take_off();
  lab.run(0.1, [&](double t) { lab.driver->set_rc(2, RcCommand{0, 30, 0, 0}, t); });
  const double last_command_s = now_s();
  const std::size_t before = lab.a->heard.size();

  lab.run(1.0);  // the agent goes silent

  std::vector<Heard> after(lab.a->heard.begin() + static_cast<std::ptrdiff_t>(before), lab.a->heard.end());
  const auto hover = std::find_if(after.begin(), after.end(), [](const Heard& h) { return h.text == "rc 0 0 0 0"; });
  ASSERT_NE(hover, after.end());
  for (auto it = after.begin(); it != hover; ++it) EXPECT_EQ(it->text, "rc 0 30 0 0");
  EXPECT_NEAR(hover->time_s - last_command_s, 0.15, 0.08);
  const auto land = std::find_if(after.begin(), after.end(), [](const Heard& h) { return h.text == "land"; });
  ASSERT_NE(land, after.end());
  EXPECT_NEAR(land->time_s - last_command_s, 0.6, 0.08);
  EXPECT_EQ(lab.driver->status(2)->flight, FlightState::landed);
}

TEST(TelloDriverLoopback, HoldKeepsCommandsFlowingOverRealSockets) {
  // Scaled-down 15 s rule: with a 0.2 s keep-alive the drone never hears nothing for long.
  Lab lab;
  lab.take_off();
  const std::size_t before = lab.a->heard.size();

  lab.run(2.0, [&](double t) { lab.driver->set_rc(2, RcCommand{}, t); });

  std::vector<Heard> hold(lab.a->heard.begin() + static_cast<std::ptrdiff_t>(before), lab.a->heard.end());
  ASSERT_GE(hold.size(), 8U);
  double max_gap_s = 0.0;
  for (std::size_t i = 1; i < hold.size(); ++i) max_gap_s = std::max(max_gap_s, hold[i].time_s - hold[i - 1].time_s);
  EXPECT_LE(max_gap_s, 0.2 + 0.08);
  EXPECT_EQ(lab.a->count("land"), 0U);
}

TEST(TelloDriverLoopback, ErrorRepliesAreSurfaced) {
  Lab lab;
  lab.a->replies["takeoff"] = "error Motor stop\r\n";
  lab.driver->start(now_s());

  lab.driver->request(2, Mission::takeoff, now_s());
  lab.run(0.3);

  const auto events = lab.driver->take_events();
  const auto error = std::find_if(events.begin(), events.end(), [](const DriverEvent& e) {
    return e.event.kind == LinkEventKind::command_error;
  });
  ASSERT_NE(error, events.end());
  EXPECT_EQ(error->vehicle_id, 2);
  EXPECT_EQ(error->event.command, "takeoff");
  EXPECT_EQ(error->event.detail, "error Motor stop");
  ASSERT_TRUE(lab.driver->status(2)->last_error.has_value());
  EXPECT_EQ(lab.driver->status(2)->last_error->detail, "error Motor stop");
}

TEST(TelloDriverLoopback, TwoDronesOnOneProcessStayApart) {
  Lab lab(fast_link(), /*two=*/true);
  lab.b->replies["takeoff"] = "error No valid imu";
  lab.driver->start(now_s());
  lab.driver->request(0, Mission::takeoff, now_s());
  lab.run(0.3);
  const udp::Endpoint state_to{kDriverIp, lab.driver->state_endpoint().port};
  auto stranger = udp::UdpSocket::open(udp::Endpoint{0x7F000004, 0}).value();

  lab.run(0.3, [&](double t) {
    lab.driver->set_rc(2, RcCommand{0, 11, 0, 0}, t);
    lab.driver->set_rc(3, RcCommand{0, 0, 22, 0}, t);
    lab.a->send_state(kStateBat83, state_to);
    lab.b->send_state(kStateBat87, state_to);
    (void)stranger.send_to(kStateBat83, state_to);
  });

  EXPECT_EQ(lab.driver->status(2)->flight, FlightState::flying);
  // Drone 3 refused the takeoff; a fresh bridge cannot know it is on the ground, so it keeps the
  // link alive with drone 3's own rc. What matters: each drone hears only its own commands.
  EXPECT_EQ(lab.driver->status(3)->flight, FlightState::unknown);
  EXPECT_GE(lab.a->count("rc 0 11 0 0"), 1U);
  EXPECT_EQ(lab.a->count("rc 0 0 22 0"), 0U);
  EXPECT_EQ(lab.b->count("rc 0 11 0 0"), 0U);
  EXPECT_GE(lab.b->count("rc 0 0 22 0"), 1U);
  EXPECT_EQ(lab.a->count("takeoff"), 1U);
  EXPECT_EQ(lab.b->count("takeoff"), 1U);
  ASSERT_TRUE(lab.driver->status(2)->last_state.has_value());
  ASSERT_TRUE(lab.driver->status(3)->last_state.has_value());
  EXPECT_EQ(lab.driver->status(2)->last_state->battery_pct, 83);
  EXPECT_EQ(lab.driver->status(3)->last_state->battery_pct, 87);
  EXPECT_TRUE(lab.driver->status(3)->last_state->mission_pad.has_value());
  EXPECT_GT(lab.driver->stats().foreign_datagrams, 0U);
  ASSERT_TRUE(lab.driver->status(3)->last_error.has_value());
  EXPECT_EQ(lab.driver->status(3)->last_error->detail, "error No valid imu");
  EXPECT_FALSE(lab.driver->status(2)->last_error.has_value());
}

TEST(TelloDriverLoopback, MalformedStateIsCountedAndDropped) {
  Lab lab;
  lab.driver->start(now_s());
  const udp::Endpoint state_to{kDriverIp, lab.driver->state_endpoint().port};

  lab.a->send_state(kStateBat83, state_to);
  lab.run(0.05);
  lab.a->send_state("pitch:x;roll:0;", state_to);
  lab.run(0.05);

  const DroneStatus* st = lab.driver->status(2);
  EXPECT_EQ(st->state_stats.accepted, 1U);
  EXPECT_EQ(st->state_stats.rejected_total(), 1U);
  EXPECT_EQ(st->last_state->battery_pct, 83) << "the bad packet did not overwrite the good one";
}

TEST(TelloDriverLoopback, RestartedDriverTakesBackAFlyingDroneWithoutTakeoff) {
  // The first driver flies the drone and is killed; a new one (a restarted bridge) shakes hands
  // again and, with the flight state unknown, flies on as soon as velocity commands arrive.
  auto fake = std::make_unique<FakeTello>(kDroneA, 0);
  TelloDriverConfig config;
  config.drones.push_back(DroneAddress{2, "127.0.0.2", std::nullopt});
  config.tello_port = fake->port();
  config.state_port = 0;
  config.local_ip = "127.0.0.1";
  config.link = fast_link();
  const auto run = [&](TelloDriver& d, double duration_s, const RcCommand* rc) {
    const double end = now_s() + duration_s;
    while (now_s() < end) {
      if (rc != nullptr) d.set_rc(2, *rc, now_s());
      ASSERT_TRUE(d.poll(now_s(), 2).has_value());
      fake->pump(now_s());
    }
  };
  const RcCommand first{0, 15, 0, 0};
  const RcCommand second{0, 25, 0, 0};
  {
    auto before = TelloDriver::create(config).value();
    before.start(now_s());
    before.request(2, Mission::takeoff, now_s());
    run(before, 0.3, &first);
    ASSERT_EQ(before.status(2)->flight, FlightState::flying);
  }
  const std::size_t restart_at = fake->heard.size();

  auto after = TelloDriver::create(config).value();
  after.start(now_s());
  run(after, 0.3, &second);

  ASSERT_GT(fake->heard.size(), restart_at + 2);
  EXPECT_EQ(fake->heard[restart_at].text, "command");  // a restarted bridge shakes hands first
  EXPECT_EQ(fake->heard[restart_at + 1].text, "rc 0 0 0 0");  // and hovers the moment it is answered
  EXPECT_EQ(after.status(2)->flight, FlightState::unknown);
  EXPECT_GE(fake->count("rc 0 25 0 0"), 1U);
  EXPECT_EQ(fake->count("takeoff"), 1U);
  EXPECT_EQ(fake->count("land"), 0U);
}

TEST(TelloDriverLoopback, DuplicateDroneAddressesAreRefused) {
  TelloDriverConfig config;
  config.drones = {DroneAddress{2, "127.0.0.2", std::nullopt}, DroneAddress{3, "127.0.0.2", std::nullopt}};
  config.state_port = 0;

  const auto sut = TelloDriver::create(config);

  EXPECT_FALSE(sut.has_value());
}

}  // namespace
}  // namespace flock::tello

namespace flock::tello {
namespace {

TEST(TelloEmulatorLoopback, DriverFliesTwoEmulatedTellosOnOnePort) {
  // The virtual lab's shape: one emulated Tello per loopback address, same port, and the driver.
  std::uint16_t port = 0;
  std::uint16_t state_port = 0;
  {
    auto probe = udp::UdpSocket::open(udp::Endpoint{kDroneA, 0}).value();
    port = probe.local_endpoint().port;
    auto state_probe = udp::UdpSocket::open(udp::Endpoint{kDriverIp, 0}).value();
    state_port = state_probe.local_endpoint().port;
  }
  TelloEmulatorEndpointConfig ec;
  ec.port = port;
  ec.state_port = state_port;
  ec.emulator.takeoff_s = 0.1;
  ec.ip = "127.0.0.2";
  auto a = TelloEmulatorEndpoint::create(ec).value();
  ec.ip = "127.0.0.3";
  ec.emulator.battery_pct = 55;
  auto b = TelloEmulatorEndpoint::create(ec).value();
  TelloDriverConfig config;
  config.drones = {DroneAddress{2, "127.0.0.2", std::nullopt}, DroneAddress{3, "127.0.0.3", std::nullopt}};
  config.tello_port = port;
  config.state_port = state_port;
  config.local_ip = "127.0.0.1";
  config.link = fast_link();
  auto driver = TelloDriver::create(config).value();
  TelloState sb;
  sb.battery_pct = 55;
  b.set_state(sb);

  driver.start(now_s());
  driver.request(0, Mission::takeoff, now_s());
  const double end = now_s() + 0.8;
  while (now_s() < end) {
    driver.set_velocity(2, WorldVelocity{0.25, 0.0, 0.0, 0.0}, 0.0, now_s());
    driver.set_velocity(3, WorldVelocity{0.0, 0.0, 0.25, 0.0}, 0.0, now_s());
    ASSERT_TRUE(driver.poll(now_s(), 1).has_value());
    ASSERT_TRUE(a.poll(now_s(), 0).has_value());
    ASSERT_TRUE(b.poll(now_s(), 0).has_value());
  }

  EXPECT_EQ(a.emulator().flight(), EmulatedFlight::flying);
  EXPECT_EQ(b.emulator().flight(), EmulatedFlight::flying);
  EXPECT_EQ(a.emulator().speed_cm_s(), 50);
  EXPECT_EQ(a.emulator().rc(), (RcCommand{0, 50, 0, 0}));
  EXPECT_EQ(b.emulator().rc(), (RcCommand{0, 0, 50, 0}));
  EXPECT_NEAR(a.emulator().world_velocity(0.0).vx_enu_mps, 0.25, 1e-9);
  ASSERT_TRUE(driver.status(3)->last_state.has_value());
  EXPECT_EQ(driver.status(3)->last_state->battery_pct, 55);
  EXPECT_EQ(driver.status(2)->last_state->battery_pct, 87);
}

}  // namespace
}  // namespace flock::tello
