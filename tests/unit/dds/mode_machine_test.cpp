// The agent's failsafe mode machine against architecture.md "Failsafes": expected modes and times
// come from the spec (pose lost: hover, then land after land_after_s; leader lost: hold, resume
// when back; emergency stop latches), not from the implementation.
#include "flock/common/dds/mode_machine.hpp"

#include <gtest/gtest.h>

namespace flock::dds {
namespace {

constexpr double kPoseTimeout_s = 0.1;
constexpr double kLandAfter_s = 0.5;
constexpr double kLeaderTimeout_s = 0.3;
constexpr double kLanding_s = 3.0;

config::FailsafeParams params() {
  config::FailsafeParams p;
  p.pose_timeout_s = kPoseTimeout_s;
  p.land_after_s = kLandAfter_s;
  p.leader_timeout_s = kLeaderTimeout_s;
  return p;
}

Freshness fresh() { return {0.0, 0.0}; }

ModeMachine flocking_follower() {
  ModeMachine sut(params(), true, kLanding_s);
  sut.on_mission(Mission::kStart, 0.0, fresh());
  return sut;
}

TEST(ModeMachine, StartsWaitingAndHovers) {
  ModeMachine sut(params(), true);
  EXPECT_EQ(sut.mode(), Mode::kWaiting);
  EXPECT_EQ(sut.action(), Action::kHover);
}

TEST(ModeMachine, StartWithPoseAndLeaderFlocks) {
  const ModeMachine sut = flocking_follower();
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
  EXPECT_EQ(sut.action(), Action::kFlock);
}

TEST(ModeMachine, StartWithoutLeaderHoldsThenFlocksWhenItAppears) {
  ModeMachine sut(params(), true);
  sut.on_mission(Mission::kStart, 0.0, {0.0, std::nullopt});
  EXPECT_EQ(sut.mode(), Mode::kHold);
  EXPECT_EQ(sut.reason(), Reason::kLeaderLost);
  EXPECT_EQ(sut.action(), Action::kHoldSeparated);
  sut.update(0.1, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, StartBeforeAnyPoseWaitsForThePose) {
  ModeMachine sut(params(), true);
  sut.on_mission(Mission::kStart, 0.0, {std::nullopt, 0.0});
  EXPECT_EQ(sut.mode(), Mode::kWaiting);
  sut.update(0.05, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, NoPoseEverNeverLands) {
  ModeMachine sut(params(), true);
  sut.update(10.0, {std::nullopt, std::nullopt});
  EXPECT_EQ(sut.mode(), Mode::kWaiting);
}

TEST(ModeMachine, PoseLostHoversAfterTimeoutThenLandsAfterLandAfter) {
  ModeMachine sut = flocking_follower();
  sut.update(1.0, {kPoseTimeout_s * 0.9, 0.0});
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
  auto t = sut.update(1.1, {kPoseTimeout_s * 1.1, 0.0});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(sut.mode(), Mode::kHold);
  EXPECT_EQ(sut.reason(), Reason::kPoseLost);
  EXPECT_EQ(sut.action(), Action::kHover);
  sut.update(1.1 + kLandAfter_s * 0.9, {1.0, 0.0});
  EXPECT_EQ(sut.mode(), Mode::kHold);
  sut.update(1.1 + kLandAfter_s, {1.0, 0.0});
  EXPECT_EQ(sut.mode(), Mode::kLanding);
  EXPECT_EQ(sut.reason(), Reason::kPoseLost);
  EXPECT_EQ(sut.action(), Action::kLand);
}

TEST(ModeMachine, PoseBackBeforeLandingResumesFlocking) {
  ModeMachine sut = flocking_follower();
  sut.update(1.0, {kPoseTimeout_s * 2, 0.0});
  ASSERT_EQ(sut.mode(), Mode::kHold);
  sut.update(1.2, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, LandingEndsLandedAndStaysDownWhenThePoseReturns) {
  ModeMachine sut = flocking_follower();
  sut.update(1.0, {1.0, 0.0});
  sut.update(1.0 + kLandAfter_s, {1.0, 0.0});
  ASSERT_EQ(sut.mode(), Mode::kLanding);
  sut.update(1.0 + kLandAfter_s + kLanding_s, fresh());
  EXPECT_EQ(sut.mode(), Mode::kLanded);
  sut.update(20.0, fresh());
  EXPECT_EQ(sut.mode(), Mode::kLanded);
}

TEST(ModeMachine, LeaderLostHoldsKeepingSeparationAndResumes) {
  ModeMachine sut = flocking_follower();
  sut.update(1.0, {0.0, kLeaderTimeout_s * 0.9});
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
  sut.update(1.1, {0.0, kLeaderTimeout_s * 1.1});
  EXPECT_EQ(sut.mode(), Mode::kHold);
  EXPECT_EQ(sut.reason(), Reason::kLeaderLost);
  EXPECT_EQ(sut.action(), Action::kHoldSeparated);
  sut.update(30.0, {0.0, 29.0});
  EXPECT_EQ(sut.mode(), Mode::kHold) << "a lost leader never makes the follower land";
  sut.update(31.0, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, LeaderHasNoLeaderToLose) {
  ModeMachine sut(params(), false);
  sut.on_mission(Mission::kStart, 0.0, {0.0, std::nullopt});
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
  sut.update(5.0, {0.0, std::nullopt});
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, OperatorHoldThenStartResumes) {
  ModeMachine sut = flocking_follower();
  sut.on_mission(Mission::kHold, 1.0, fresh());
  EXPECT_EQ(sut.mode(), Mode::kHold);
  EXPECT_EQ(sut.reason(), Reason::kOperator);
  sut.update(5.0, fresh());
  EXPECT_EQ(sut.mode(), Mode::kHold) << "an operator hold lasts until START";
  sut.on_mission(Mission::kStart, 6.0, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, EmergencyStopLatchesFromEveryModeUntilTakeoff) {
  for (Mission before : {Mission::kStart, Mission::kHold, Mission::kLand}) {
    ModeMachine sut = flocking_follower();
    sut.on_mission(before, 1.0, fresh());
    sut.on_mission(Mission::kEmergencyStop, 2.0, fresh());
    EXPECT_EQ(sut.mode(), Mode::kEmergency);
    EXPECT_EQ(sut.action(), Action::kMotorsOff);
    sut.on_mission(Mission::kStart, 3.0, fresh());
    sut.update(4.0, fresh());
    EXPECT_EQ(sut.mode(), Mode::kEmergency) << "START must not re-arm after an emergency stop";
    sut.on_mission(Mission::kTakeoff, 5.0, fresh());
    EXPECT_EQ(sut.mode(), Mode::kWaiting);
  }
}

TEST(ModeMachine, LandMissionLands) {
  ModeMachine sut = flocking_follower();
  sut.on_mission(Mission::kLand, 1.0, fresh());
  EXPECT_EQ(sut.mode(), Mode::kLanding);
  EXPECT_EQ(sut.reason(), Reason::kOperator);
}

TEST(ModeMachine, StartDuringPoseLossResumesFlockingWhenThePoseReturns) {
  ModeMachine sut(params(), true);
  sut.update(0.0, fresh());
  sut.update(1.0, {1.0, 0.0});
  ASSERT_EQ(sut.reason(), Reason::kPoseLost);
  sut.on_mission(Mission::kStart, 1.1, {1.1, 0.0});
  EXPECT_EQ(sut.mode(), Mode::kHold);
  sut.update(1.2, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

}  // namespace
}  // namespace flock::dds
