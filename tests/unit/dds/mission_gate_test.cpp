// MissionGate (issue 9, item 1) and ArmingGuard (item 5): an EMERGENCY_STOP passes whatever its
// stamp; other missions are ordered per writer by seq, never by stamps across writers; a stamp far
// in the future is refused, naming the sender. After a TAKEOFF, EMERGENCY commands in flight are
// ignored until the commander sends a non-EMERGENCY command (it applied the TAKEOFF).
#include "flock/common/dds/mission_gate.hpp"

#include <gtest/gtest.h>

namespace flock::dds {
namespace {

constexpr std::int64_t kNowNs = 1'800'000'000'000'000'000;  // any wall time
constexpr std::int64_t kSecondNs = 1'000'000'000;

WriterGuid guid(std::uint8_t host) {
  WriterGuid g{};
  g[0] = host;
  g[15] = 0x03;
  return g;
}

msg::MissionCommand mission(msg::MissionKind kind, std::uint32_t seq, std::int64_t stamp_ns) {
  msg::MissionCommand m;
  m.kind(kind);
  m.seq(seq);
  m.stamp_ns(stamp_ns);
  return m;
}

TEST(MissionGate, EmergencyStopPassesAfterAFutureStampedMissionOfAnotherWriter) {
  MissionGate sut(1.0);
  // The operator whose clock is 60 s ahead: refused, naming that writer.
  const auto start = sut.check(mission(msg::MISSION_START, 1, kNowNs + 60 * kSecondNs), guid(1), kNowNs);
  EXPECT_FALSE(start.accept);
  EXPECT_TRUE(start.warn);
  EXPECT_NE(start.reason.find(to_string(guid(1))), std::string::npos) << start.reason;
  // A normal operator's e-stop, stamped 60 s "before" the refused one: obeyed.
  EXPECT_TRUE(sut.check(mission(msg::MISSION_EMERGENCY_STOP, 1, kNowNs), guid(2), kNowNs).accept);
}

TEST(MissionGate, EmergencyStopPassesWhateverItsStampOrSeq) {
  MissionGate sut(1.0);
  EXPECT_TRUE(sut.check(mission(msg::MISSION_HOLD, 5, kNowNs), guid(1), kNowNs).accept);
  // Future stamp: obeyed, with a warning.
  const auto future = sut.check(mission(msg::MISSION_EMERGENCY_STOP, 6, kNowNs + 3600 * kSecondNs), guid(1), kNowNs);
  EXPECT_TRUE(future.accept);
  EXPECT_TRUE(future.warn);
  // Old stamp and a seq that went back (a restarted writer): obeyed.
  EXPECT_TRUE(sut.check(mission(msg::MISSION_EMERGENCY_STOP, 1, 0), guid(1), kNowNs).accept);
}

TEST(MissionGate, OtherMissionsAreOrderedPerWriterBySeq) {
  MissionGate sut(1.0);
  EXPECT_TRUE(sut.check(mission(msg::MISSION_START, 10, kNowNs), guid(1), kNowNs).accept);
  EXPECT_FALSE(sut.check(mission(msg::MISSION_HOLD, 10, kNowNs), guid(1), kNowNs).accept);  // duplicate
  EXPECT_FALSE(sut.check(mission(msg::MISSION_HOLD, 9, kNowNs), guid(1), kNowNs).accept);   // replay
  EXPECT_TRUE(sut.check(mission(msg::MISSION_HOLD, 11, kNowNs), guid(1), kNowNs).accept);
  // Another writer has its own sequence: seq 1 is its first sample.
  EXPECT_TRUE(sut.check(mission(msg::MISSION_LAND, 1, kNowNs), guid(2), kNowNs).accept);
}

TEST(MissionGate, StampsOfDifferentWritersAreNotCompared) {
  MissionGate sut(1.0);
  // Writer 1's clock is 0.9 s ahead (inside the bound); writer 2's is 30 s behind. Both count.
  EXPECT_TRUE(sut.check(mission(msg::MISSION_START, 1, kNowNs + 9 * kSecondNs / 10), guid(1), kNowNs).accept);
  EXPECT_TRUE(sut.check(mission(msg::MISSION_HOLD, 1, kNowNs - 30 * kSecondNs), guid(2), kNowNs).accept);
}

TEST(MissionGate, FutureBoundIsInclusive) {
  MissionGate sut(1.0);
  EXPECT_TRUE(sut.check(mission(msg::MISSION_START, 1, kNowNs + kSecondNs), guid(1), kNowNs).accept);
  EXPECT_FALSE(sut.check(mission(msg::MISSION_START, 2, kNowNs + kSecondNs + 1000), guid(2), kNowNs).accept);
}

TEST(ArmingGuard, EmergencyCommandsInFlightAfterTakeoffAreIgnored) {
  ArmingGuard sut;
  EXPECT_TRUE(sut.obey_emergency_command(msg::MODE_EMERGENCY));  // no takeoff yet: obeyed
  sut.on_takeoff();
  EXPECT_FALSE(sut.obey_emergency_command(msg::MODE_EMERGENCY));  // still in flight
  EXPECT_FALSE(sut.obey_emergency_command(msg::MODE_EMERGENCY));  // however many
  EXPECT_FALSE(sut.obey_emergency_command(msg::MODE_WAITING));    // the agent re-armed
  EXPECT_TRUE(sut.obey_emergency_command(msg::MODE_EMERGENCY));   // a new emergency: obeyed
}

TEST(ArmingGuard, NonEmergencyCommandsAreNeverEmergencies) {
  ArmingGuard sut;
  for (auto m : {msg::MODE_WAITING, msg::MODE_FLOCKING, msg::MODE_HOLD, msg::MODE_LANDING, msg::MODE_LANDED}) {
    EXPECT_FALSE(sut.obey_emergency_command(m));
  }
}

}  // namespace
}  // namespace flock::dds
