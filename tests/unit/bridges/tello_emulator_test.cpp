// TelloEmulator (the drone side, for the virtual lab): SDK mode, replies, the inverse rc
// mapping, the 15 s auto-land, the state string, and a closed loop with TelloLink.

#include "flock/tello/tello_emulator.hpp"
#include "flock/tello/tello_link.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace flock::tello {
namespace {

TEST(TelloEmulator, IgnoresEverythingBeforeCommand) {
  // Tello SDK 2.0: the drone enters SDK mode on `command`; before it, nothing is answered or obeyed.
  TelloEmulator sut;

  EXPECT_FALSE(sut.handle("takeoff", 0.0).has_value());
  EXPECT_FALSE(sut.handle("rc 0 50 0 0", 0.0).has_value());
  EXPECT_FALSE(sut.handle("emergency", 0.0).has_value());
  EXPECT_FALSE(sut.handle("speed 20", 0.0).has_value());
  sut.tick(1.0);
  EXPECT_FALSE(sut.sdk_mode());
  EXPECT_EQ(sut.flight(), EmulatedFlight::landed);
  EXPECT_EQ(sut.ignored_before_command(), 4U);
  EXPECT_EQ(sut.handle("command\r\n", 0.1)->text, "ok");
  EXPECT_TRUE(sut.sdk_mode());
  EXPECT_EQ(sut.speed_cm_s(), 100) << "the `speed 20` before `command` was not applied";
  EXPECT_EQ(sut.handle("takeoff", 0.2)->text, "ok");
  EXPECT_EQ(sut.ignored_before_command(), 4U);
}

TEST(TelloEmulator, TakeoffRepliesOkWhenAirborne) {
  TelloEmulator sut(TelloEmulatorParams{.takeoff_s = 2.0});
  (void)sut.handle("command", 0.0);

  const auto reply = sut.handle("takeoff", 1.0);
  sut.tick(2.9);
  const auto during = sut.flight();
  sut.tick(3.0);

  ASSERT_TRUE(reply.has_value());
  EXPECT_EQ(reply->text, "ok");
  EXPECT_DOUBLE_EQ(reply->due_s, 3.0);
  EXPECT_EQ(during, EmulatedFlight::taking_off);
  EXPECT_EQ(sut.flight(), EmulatedFlight::flying);
}

TEST(TelloEmulator, RcIsSilentAndInvertsTheMappingForYaw90) {
  TelloEmulator sut(TelloEmulatorParams{.takeoff_s = 0.0});
  (void)sut.handle("command", 0.0);
  (void)sut.handle("speed 50", 0.0);
  (void)sut.handle("takeoff", 0.0);
  sut.tick(0.0);

  const auto reply = sut.handle("rc 50 0 20 0", 0.1);
  const auto v = sut.world_velocity(std::numbers::pi / 2.0);

  EXPECT_FALSE(reply.has_value());
  // Facing north, 50 % right of 50 cm/s is 0.25 m/s east; 20 % up is 0.1 m/s.
  EXPECT_NEAR(v.vx_enu_mps, 0.25, 1e-12);
  EXPECT_NEAR(v.vy_enu_mps, 0.0, 1e-12);
  EXPECT_NEAR(v.vz_enu_mps, 0.1, 1e-12);
}

TEST(TelloEmulator, WorldVelocityInvertsMapWorldVelocityToRc) {
  TelloEmulator sut(TelloEmulatorParams{.takeoff_s = 0.0});
  (void)sut.handle("command", 0.0);
  (void)sut.handle("takeoff", 0.0);
  sut.tick(0.0);
  const WorldVelocity in{0.3, -0.2, 0.1, 0.0};

  for (const double yaw : {0.0, 0.7, std::numbers::pi / 2.0, std::numbers::pi, -2.0}) {
    (void)sut.handle(format_rc(map_world_velocity_to_rc(in, yaw, RcScale{100, 100.0})), 1.0);
    const auto out = sut.world_velocity(yaw);

    EXPECT_NEAR(out.vx_enu_mps, in.vx_enu_mps, 0.01) << yaw;  // 1 % quantisation of 1 m/s
    EXPECT_NEAR(out.vy_enu_mps, in.vy_enu_mps, 0.01) << yaw;
    EXPECT_NEAR(out.vz_enu_mps, in.vz_enu_mps, 0.01) << yaw;
  }
}

TEST(TelloEmulator, LandsByItselfAfter15sWithoutACommand) {
  TelloEmulator sut(TelloEmulatorParams{.takeoff_s = 0.0, .land_s = 1.0});
  (void)sut.handle("command", 0.0);
  (void)sut.handle("takeoff", 0.0);
  sut.tick(0.0);
  (void)sut.handle("rc 0 0 0 0", 1.0);

  sut.tick(15.9);
  const auto before = sut.flight();
  sut.tick(16.0);

  EXPECT_EQ(before, EmulatedFlight::flying);
  EXPECT_EQ(sut.flight(), EmulatedFlight::landing);
  EXPECT_EQ(sut.auto_landings(), 1U);
}

TEST(TelloEmulator, UnknownCommandsAndBadSpeedAreAnswered) {
  TelloEmulator sut;
  (void)sut.handle("command", 0.0);

  EXPECT_EQ(sut.handle("flip x", 0.0)->text, "unknown command: flip x");
  EXPECT_EQ(sut.handle("speed 5", 0.0)->text, "error");
  EXPECT_EQ(sut.handle("land", 0.0)->text, "error");
  EXPECT_EQ(sut.handle("battery?", 0.0)->text, "87");
}

TEST(TelloEmulator, StateStringMatchesTheRealSampleAndParsesBack) {
  TelloState s;
  s.pitch_deg = 1;
  s.roll_deg = 5;
  s.yaw_deg = 0;
  s.vgx_dm_s = 0;
  s.vgy_dm_s = 0;
  s.vgz_dm_s = 0;
  s.temp_low_c = 43;
  s.temp_high_c = 46;
  s.tof_cm = 10;
  s.height_cm = 0;
  s.battery_pct = 83;
  s.baro_m = 150.12;
  s.motor_time_s = 0;
  s.agx_mg = 15.0;
  s.agy_mg = -97.0;
  s.agz_mg = -988.0;

  const auto sut = format_state(s);

  EXPECT_EQ(sut,
            "pitch:1;roll:5;yaw:0;vgx:0;vgy:0;vgz:0;templ:43;temph:46;tof:10;h:0;bat:83;baro:150.12;time:0;"
            "agx:15.00;agy:-97.00;agz:-988.00;\r\n");
  EXPECT_TRUE(parse_state(sut).has_value());
}

TEST(TelloEmulator, ClosedLoopWithTelloLinkHoldsFiveMinutesWithoutAutoLanding) {
  // TelloLink against the emulator in simulated time: handshake, takeoff, 10 s of commands, then
  // the agent goes silent for almost five minutes. The link hovers the drone and its keep-alive
  // must stop the emulator's 15 s auto-land from ever firing.
  TelloLinkParams params;
  params.land_after_s = 1e9;  // the link never lands by itself here
  TelloLink link(params);
  TelloEmulator drone(TelloEmulatorParams{.takeoff_s = 3.0, .land_s = 2.0});
  std::vector<EmulatorReply> due;
  link.start(0.0);
  link.request(Mission::takeoff, 0.0);

  for (double t = 0.0; t < 300.0; t += 0.01) {
    if (t < 10.0) link.set_rc(RcCommand{0, 10, 0, 0}, t);  // then the agent goes silent
    for (auto it = due.begin(); it != due.end();) {
      if (it->due_s <= t) {
        link.on_reply(it->text, t);
        it = due.erase(it);
      } else {
        ++it;
      }
    }
    link.tick(t);
    for (const auto& text : link.take_outgoing()) {
      if (auto r = drone.handle(text, t)) due.push_back(*r);
    }
    (void)link.take_events();
    drone.tick(t);
  }

  EXPECT_EQ(drone.ignored_before_command(), 0U) << "the link's first datagram is `command`";
  EXPECT_EQ(drone.flight(), EmulatedFlight::flying);
  EXPECT_EQ(drone.auto_landings(), 0U);
  EXPECT_EQ(drone.rc(), kRcHover) << "the link's watchdog turned the silent agent into a hover";
  EXPECT_EQ(drone.speed_cm_s(), 100);
}

}  // namespace
}  // namespace flock::tello
