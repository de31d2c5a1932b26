// TelloLink with simulated time: handshake order (`command` is the first datagram, whatever was
// requested before it or how long the drone takes to answer it), replied commands, retries, error
// replies, rc rate limiting, the watchdog and the 15 s auto-land rule over a long hold.

#include "flock/tello/tello_link.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace flock::tello {
namespace {

struct Sent {
  double time_s;
  std::string text;
};

/// A simulated drone: answers commands after reply_delay_s according to `replies` (a command
/// not listed is answered "ok"; an empty reply means silence). rc is never answered.
class SimulatedTello {
 public:
  explicit SimulatedTello(TelloLink& link) : link_(link) {}

  std::map<std::string, std::string> replies;
  double reply_delay_s = 0.02;
  std::vector<Sent> sent;

  void run_until(double end_s, double dt_s = 0.01, const std::function<void(double)>& each_step = {}) {
    for (; now_ < end_s - 1e-9; now_ += dt_s) {
      if (each_step) each_step(now_);
      deliver_due(now_);
      link_.tick(now_);
      collect(now_);
    }
  }
  void collect(double now_s) {
    for (auto& text : link_.take_outgoing()) {
      sent.push_back({now_s, text});
      if (text.starts_with("rc ")) continue;
      const auto it = replies.find(text);
      const std::string reply = it == replies.end() ? "ok" : it->second;
      if (!reply.empty()) due_.push_back({now_s + reply_delay_s, reply});
    }
  }
  [[nodiscard]] double now() const { return now_; }
  [[nodiscard]] std::vector<std::string> texts() const {
    std::vector<std::string> out;
    for (const auto& s : sent) out.push_back(s.text);
    return out;
  }
  [[nodiscard]] std::size_t count(std::string_view text) const {
    return static_cast<std::size_t>(std::count_if(sent.begin(), sent.end(), [&](const Sent& s) { return s.text == text; }));
  }

 private:
  void deliver_due(double now_s) {
    for (auto it = due_.begin(); it != due_.end();) {
      if (it->time_s <= now_s) {
        link_.on_reply(it->text, now_s);
        it = due_.erase(it);
      } else {
        ++it;
      }
    }
  }
  TelloLink& link_;
  std::vector<Sent> due_;
  double now_ = 0.0;
};

std::vector<LinkEvent> events_of(TelloLink& link, LinkEventKind kind, std::vector<LinkEvent>& log) {
  for (auto& e : link.take_events()) log.push_back(std::move(e));
  std::vector<LinkEvent> out;
  for (const auto& e : log) {
    if (e.kind == kind) out.push_back(e);
  }
  return out;
}

TEST(TelloLink, CommandFirstThenHoverThenSpeed) {
  TelloLink sut(TelloLinkParams{.speed_cm_s = 60});
  SimulatedTello drone(sut);
  sut.request(Mission::takeoff, 0.0);
  sut.set_rc(RcCommand{10, 0, 0, 0}, 0.0);

  sut.start(0.0);
  drone.collect(0.0);
  drone.run_until(1.0);

  // Tello SDK 2.0: the drone enters SDK mode on `command`; nothing may come before it. The hover
  // (issue 9 item 7) goes out right after `command` is acknowledged, then the speed scale.
  const auto texts = drone.texts();
  ASSERT_GE(texts.size(), 4U);
  EXPECT_EQ(texts[0], "command");
  EXPECT_EQ(texts[1], "rc 0 0 0 0");
  EXPECT_EQ(texts[2], "speed 60");
  EXPECT_EQ(texts[3], "takeoff");
  EXPECT_EQ(sut.phase(), LinkPhase::ready);
}

TEST(TelloLink, OnlyCommandGoesOutAtStartAndTheHoverTheMomentItIsAcknowledged) {
  TelloLink sut;

  sut.start(5.0);
  const auto at_start = sut.take_outgoing();
  const bool acknowledged_before = sut.command_acknowledged();
  sut.on_reply("ok", 5.3);
  const auto at_ack = sut.take_outgoing();

  EXPECT_EQ(at_start, std::vector<std::string>{"command"});
  EXPECT_FALSE(acknowledged_before);
  EXPECT_TRUE(sut.command_acknowledged());
  ASSERT_FALSE(at_ack.empty());
  EXPECT_EQ(at_ack[0], "rc 0 0 0 0");
}

TEST(TelloLink, NothingButCommandGoesOutUntilTheDroneAnswersItWhateverTheWatchdogSays) {
  // A fresh link to a drone that does not answer `command` for 6 s: velocity commands and a
  // takeoff are waiting, and the silence of the agent passes the watchdog's hover (0.25 s) and land
  // (2 s) times. The drone is not in SDK mode and flies nothing of ours: only `command` (and its
  // retries) may reach it. Once it answers, the first thing after `command` is the hover.
  TelloLinkParams params;
  params.hover_after_s = 0.25;
  params.land_after_s = 2.0;
  params.handshake_timeout_s = 1.0;
  params.handshake_backoff_s = 2.0;
  TelloLink sut(params);
  SimulatedTello drone(sut);
  drone.replies["command"] = "";  // silent
  sut.set_rc(RcCommand{0, 30, 0, 0}, 0.0);
  sut.request(Mission::takeoff, 0.0);

  sut.start(0.0);
  drone.collect(0.0);
  drone.run_until(6.0);
  const auto unanswered = drone.texts();
  drone.replies.erase("command");  // the drone answers from now on
  drone.run_until(8.0);

  ASSERT_FALSE(unanswered.empty());
  for (const auto& text : unanswered) EXPECT_EQ(text, "command") << "sent before `command` was answered";
  ASSERT_GT(drone.sent.size(), unanswered.size() + 1);
  EXPECT_EQ(drone.sent[unanswered.size()].text, "command") << "the attempt the drone answers";
  EXPECT_EQ(drone.sent[unanswered.size() + 1].text, "rc 0 0 0 0");
  EXPECT_GE(drone.sent[unanswered.size() + 1].time_s,
            drone.sent[unanswered.size()].time_s + drone.reply_delay_s - 1e-9)
      << "the hover waited for the `ok`";
  EXPECT_TRUE(sut.command_acknowledged());
}

TEST(TelloLink, AnEmergencyBeforeStartWaitsForCommandThenFollowsItAtOnce) {
  TelloLink sut;

  sut.request(Mission::emergency, 0.0);
  const auto before_start = sut.take_outgoing();
  sut.start(1.0);
  const auto at_start = sut.take_outgoing();

  EXPECT_TRUE(before_start.empty());
  EXPECT_EQ(at_start, (std::vector<std::string>{"command", "emergency"}));
  EXPECT_EQ(sut.flight(), FlightState::landed);
}

TEST(TelloLink, NoHoverAtStartForADroneKnownToBeLanded) {
  TelloLink sut;
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);
  drone.run_until(1.0);
  sut.request(Mission::land, 1.0);  // unknown -> landing -> landed
  drone.collect(1.0);
  drone.run_until(2.0);
  ASSERT_EQ(sut.flight(), FlightState::landed);
  drone.sent.clear();

  sut.start(2.0);  // a re-handshake of a landed drone
  drone.collect(2.0);
  drone.run_until(3.0);

  EXPECT_EQ(drone.count("command"), 1U);
  EXPECT_EQ(drone.count("rc 0 0 0 0"), 0U);
}

TEST(TelloLink, NothingIsSentBeforeStart) {
  TelloLink sut;
  sut.request(Mission::takeoff, 0.0);
  sut.request(Mission::land, 0.0);
  sut.request(Mission::emergency, 0.0);
  sut.set_rc(RcCommand{10, 0, 0, 0}, 0.0);
  sut.tick(5.0);
  sut.tick(10.0);  // past hover_after_s and land_after_s

  EXPECT_TRUE(sut.take_outgoing().empty());
}

TEST(TelloLink, HandshakeIsRetriedThreeTimesThenBacksOff) {
  TelloLink sut(TelloLinkParams{.handshake_timeout_s = 1.0, .handshake_backoff_s = 2.0});
  SimulatedTello drone(sut);
  drone.replies["command"] = "";  // silent drone
  std::vector<LinkEvent> log;

  sut.start(0.0);
  drone.collect(0.0);
  drone.run_until(4.5);

  // attempts at 0, 1, 2 s; failure at 3 s; next handshake at 5 s.
  std::vector<double> command_s;
  for (const auto& sent : drone.sent) {
    if (sent.text == "command") command_s.push_back(sent.time_s);
  }
  ASSERT_EQ(command_s.size(), 3U);
  EXPECT_NEAR(command_s[0], 0.0, 1e-9);
  EXPECT_NEAR(command_s[1], 1.0, 0.011);
  EXPECT_NEAR(command_s[2], 2.0, 0.011);
  EXPECT_EQ(events_of(sut, LinkEventKind::handshake_failed, log).size(), 1U);
  EXPECT_EQ(sut.phase(), LinkPhase::failed);
  drone.run_until(5.1);
  EXPECT_EQ(drone.count("command"), 4U);
}

TEST(TelloLink, TakeoffWaitsForOkBeforeAnyRc) {
  TelloLink sut;
  SimulatedTello drone(sut);
  drone.reply_delay_s = 3.0;  // takeoff takes seconds
  sut.start(0.0);
  drone.collect(0.0);
  drone.run_until(6.5);  // handshake ok at 3 s, speed ok at 6 s
  ASSERT_EQ(sut.phase(), LinkPhase::ready);
  (void)sut.take_events();
  const std::size_t before = drone.sent.size();

  sut.request(Mission::takeoff, drone.now());
  drone.collect(drone.now());
  drone.run_until(10.0, 0.01, [&](double t) { sut.set_rc(RcCommand{0, 20, 0, 0}, t); });

  // Between "takeoff" and its ok (3 s later) nothing else is sent; then rc flows.
  ASSERT_GT(drone.sent.size(), before + 1);
  EXPECT_EQ(drone.sent[before].text, "takeoff");
  const double takeoff_s = drone.sent[before].time_s;
  for (std::size_t i = before + 1; i < drone.sent.size(); ++i) {
    EXPECT_GE(drone.sent[i].time_s, takeoff_s + 3.0 - 1e-9) << drone.sent[i].text;
  }
  EXPECT_EQ(sut.flight(), FlightState::flying);
  EXPECT_EQ(drone.sent.back().text, "rc 0 20 0 0");
}

TEST(TelloLink, LandWaitsForOkAndStopsRc) {
  TelloLink sut;
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);
  drone.run_until(1.0, 0.01, [&](double t) { sut.set_rc(RcCommand{0, 0, 10, 0}, t); });
  ASSERT_EQ(sut.flight(), FlightState::flying);
  drone.reply_delay_s = 2.0;

  sut.request(Mission::land, drone.now());
  const std::size_t land_at = drone.sent.size();
  drone.collect(drone.now());
  EXPECT_EQ(sut.flight(), FlightState::landing);
  drone.run_until(4.0, 0.01, [&](double t) { sut.set_rc(RcCommand{0, 0, 10, 0}, t); });

  ASSERT_EQ(drone.sent[land_at].text, "land");
  EXPECT_EQ(drone.sent.size(), land_at + 1) << "nothing after land: " << drone.sent.back().text;
  EXPECT_EQ(sut.flight(), FlightState::landed);
}

TEST(TelloLink, RepliedCommandsAreAtLeastATenthOfASecondApart) {
  TelloLink sut;
  SimulatedTello drone(sut);
  drone.reply_delay_s = 0.0;
  sut.start(0.0);
  drone.collect(0.0);

  drone.run_until(1.0, 0.001);

  std::vector<double> replied;
  for (const auto& s : drone.sent) {
    if (!s.text.starts_with("rc ")) replied.push_back(s.time_s);
  }
  ASSERT_GE(replied.size(), 2U);
  for (std::size_t i = 1; i < replied.size(); ++i) EXPECT_GE(replied[i] - replied[i - 1], 0.1 - 1e-9);
}

TEST(TelloLink, ErrorReplyIsSurfacedAndNotRetried) {
  TelloLink sut;
  SimulatedTello drone(sut);
  drone.replies["takeoff"] = "error No valid imu\r\n";
  std::vector<LinkEvent> log;
  sut.start(0.0);
  drone.collect(0.0);

  sut.request(Mission::takeoff, 0.0);
  drone.run_until(2.0);

  const auto errors = events_of(sut, LinkEventKind::command_error, log);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].command, "takeoff");
  EXPECT_EQ(errors[0].detail, "error No valid imu");
  EXPECT_EQ(drone.count("takeoff"), 1U);
  EXPECT_EQ(sut.flight(), FlightState::unknown) << "a fresh link never saw this drone land";
}

TEST(TelloLink, RefusedTakeoffAfterALandingStaysLanded) {
  TelloLink sut;
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);
  sut.request(Mission::land, 0.0);
  drone.run_until(1.0);
  ASSERT_EQ(sut.flight(), FlightState::landed);
  drone.replies["takeoff"] = "error No valid imu";

  sut.request(Mission::takeoff, 1.0);
  drone.collect(1.0);
  drone.run_until(2.0);

  EXPECT_EQ(drone.count("takeoff"), 2U);
  EXPECT_EQ(sut.flight(), FlightState::landed);
}

TEST(TelloLink, LostReplyIsRetriedThenTimesOut) {
  TelloLinkParams params;
  params.land_timeout_s = 2.0;
  params.land_after_s = 100.0;  // keep the watchdog out of this test
  TelloLink sut(params);
  SimulatedTello drone(sut);
  std::vector<LinkEvent> log;
  sut.start(0.0);
  drone.collect(0.0);
  drone.run_until(0.5);
  drone.replies["land"] = "";

  sut.request(Mission::land, drone.now());
  drone.collect(drone.now());
  drone.run_until(7.0);

  EXPECT_EQ(drone.count("land"), 3U);
  EXPECT_EQ(events_of(sut, LinkEventKind::command_timeout, log).size(), 1U);
  EXPECT_EQ(sut.flight(), FlightState::unknown);
}

TEST(TelloLink, EmergencyJumpsAnInFlightTakeoff) {
  TelloLink sut;
  SimulatedTello drone(sut);
  drone.reply_delay_s = 5.0;
  sut.start(0.0);
  drone.collect(0.0);
  drone.run_until(10.5);
  sut.request(Mission::takeoff, drone.now());
  sut.request(Mission::land, drone.now());
  drone.collect(drone.now());

  sut.request(Mission::emergency, drone.now() + 0.01);
  drone.collect(drone.now());

  EXPECT_EQ(drone.sent.back().text, "emergency");
  EXPECT_EQ(drone.count("land"), 0U) << "queued land is dropped after an emergency";
  EXPECT_EQ(sut.flight(), FlightState::landed);
}

TEST(TelloLink, RcIsRateLimited) {
  TelloLinkParams params;
  params.rc_min_interval_s = 0.05;
  TelloLink sut(params);
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);
  drone.run_until(1.0);
  const std::size_t before = drone.sent.size();
  int value = 0;

  // A new velocity every millisecond for one second.
  drone.run_until(2.0, 0.001, [&](double t) { sut.set_rc(RcCommand{0, ++value % 50, 0, 0}, t); });

  std::size_t rc = 0;
  for (std::size_t i = before; i < drone.sent.size(); ++i) rc += drone.sent[i].text.starts_with("rc ") ? 1 : 0;
  EXPECT_LE(rc, 21U);
  EXPECT_GE(rc, 19U);
}

TEST(TelloLink, WatchdogHoversThenLands) {
  TelloLinkParams params;
  params.hover_after_s = 0.25;
  params.land_after_s = 2.0;
  TelloLink sut(params);
  SimulatedTello drone(sut);
  std::vector<LinkEvent> log;
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);
  drone.run_until(2.0, 0.01, [&](double t) { sut.set_rc(RcCommand{0, 30, 0, 0}, t); });
  ASSERT_EQ(drone.sent.back().text, "rc 0 30 0 0");
  const double last_velocity_s = drone.now() - 0.01;
  const std::size_t before = drone.sent.size();

  drone.run_until(6.0);  // velocity commands stop

  std::vector<Sent> after(drone.sent.begin() + static_cast<std::ptrdiff_t>(before), drone.sent.end());
  ASSERT_GE(after.size(), 2U);
  EXPECT_EQ(after[0].text, "rc 0 0 0 0");
  EXPECT_NEAR(after[0].time_s, last_velocity_s + 0.25, 0.011);
  const auto land = std::find_if(after.begin(), after.end(), [](const Sent& s) { return s.text == "land"; });
  ASSERT_NE(land, after.end());
  EXPECT_NEAR(land->time_s, last_velocity_s + 2.0, 0.011);
  for (auto it = after.begin(); it != land; ++it) EXPECT_EQ(it->text, "rc 0 0 0 0");
  EXPECT_EQ(events_of(sut, LinkEventKind::watchdog_hover, log).size(), 1U);
  EXPECT_EQ(events_of(sut, LinkEventKind::watchdog_land, log).size(), 1U);
  EXPECT_EQ(sut.flight(), FlightState::landed);
  EXPECT_EQ(drone.count("land"), 1U);
}

TEST(TelloLink, LongHoldNeverLeavesTheDrone15sWithoutACommand) {
  // Ten minutes of hold: the agent sends the same zero velocity at 10 Hz.
  TelloLink sut;
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);
  double next_velocity_s = 0.0;

  drone.run_until(600.0, 0.01, [&](double t) {
    if (t >= next_velocity_s) {
      sut.set_rc(kRcHover, t);
      next_velocity_s += 0.1;
    }
  });

  ASSERT_GT(drone.sent.size(), 100U);
  double max_gap_s = 0.0;
  for (std::size_t i = 1; i < drone.sent.size(); ++i) {
    max_gap_s = std::max(max_gap_s, drone.sent[i].time_s - drone.sent[i - 1].time_s);
  }
  max_gap_s = std::max(max_gap_s, 600.0 - drone.sent.back().time_s);
  EXPECT_LE(max_gap_s, 1.0 + 0.011);
  EXPECT_LT(max_gap_s, 15.0);
  EXPECT_EQ(sut.flight(), FlightState::flying);
  EXPECT_EQ(drone.count("land"), 0U);
}

TEST(TelloLink, RestartedLinkKeepsAnUnknownDroneAliveThenLandsWithoutCommands) {
  // After a bridge restart the drone may be airborne: rc keep-alive until the watchdog lands it.
  TelloLinkParams params;
  params.land_after_s = 5.0;
  TelloLink sut(params);
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);

  drone.run_until(8.0);

  EXPECT_EQ(sut.flight(), FlightState::landed);
  EXPECT_EQ(drone.count("land"), 1U);
  EXPECT_GE(drone.count("rc 0 0 0 0"), 4U);
  double max_gap_s = 0.0;
  for (std::size_t i = 1; i < drone.sent.size(); ++i) {
    max_gap_s = std::max(max_gap_s, drone.sent[i].time_s - drone.sent[i - 1].time_s);
  }
  EXPECT_LE(max_gap_s, 1.0 + 0.011);
}

TEST(TelloLink, UnsolicitedReplyIsSurfaced) {
  TelloLink sut;
  std::vector<LinkEvent> log;
  sut.start(0.0);
  (void)sut.take_outgoing();
  sut.on_reply("ok", 0.05);  // answers "command"

  sut.on_reply("ok", 0.06);  // nothing awaits a reply

  EXPECT_EQ(events_of(sut, LinkEventKind::unexpected_reply, log).size(), 1U);
}

}  // namespace
}  // namespace flock::tello

namespace flock::tello {
namespace {

TEST(TelloLink, RepeatedTakeoffWhileFlyingIsIgnored) {
  TelloLink sut;
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);
  drone.run_until(1.0);
  ASSERT_EQ(sut.flight(), FlightState::flying);

  sut.request(Mission::takeoff, 1.0);
  sut.request(Mission::takeoff, 1.5);
  drone.collect(1.5);
  drone.run_until(2.0);

  EXPECT_EQ(drone.count("takeoff"), 1U);
  EXPECT_EQ(sut.flight(), FlightState::flying);
}

TEST(TelloLink, RepeatedLandWhileLandedIsIgnored) {
  TelloLink sut;
  SimulatedTello drone(sut);
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);
  drone.run_until(1.0);
  sut.request(Mission::land, 1.0);
  sut.request(Mission::land, 1.0);
  drone.collect(1.0);
  drone.run_until(2.0);

  sut.request(Mission::land, 2.0);
  drone.collect(2.0);
  drone.run_until(3.0);

  EXPECT_EQ(drone.count("land"), 1U);
  EXPECT_EQ(sut.flight(), FlightState::landed);
}

TEST(TelloLink, RefusedTakeoffAfterARestartKeepsTheDroneAlive) {
  // The restarted bridge does not know the drone flies; the drone refuses the takeoff. The link
  // must keep sending rc rather than assume the drone landed.
  TelloLinkParams params;
  params.land_after_s = 100.0;
  TelloLink sut(params);
  SimulatedTello drone(sut);
  drone.replies["takeoff"] = "error Motor stop";
  sut.start(0.0);
  drone.collect(0.0);
  sut.request(Mission::takeoff, 0.0);

  drone.run_until(5.0);

  EXPECT_EQ(sut.flight(), FlightState::unknown);
  EXPECT_GE(drone.count("rc 0 0 0 0"), 3U);
}

}  // namespace
}  // namespace flock::tello
