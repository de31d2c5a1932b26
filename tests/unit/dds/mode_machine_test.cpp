// The agent's failsafe mode machine against architecture.md "Failsafes": expected modes and times
// come from the spec (pose lost: hover, then land after land_after_s; leader lost: hold, resume
// when back; emergency stop latches), not from the implementation.
#include "flock/common/failsafe/mode_machine.hpp"

#include <gtest/gtest.h>

namespace flock::failsafe {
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

// A pose lost while the process re-creates its DDS participant (docs/security.md): hover for
// reconnect_hold_s (5 s by default) instead of land_after_s, resume when the pose is back, land
// once it is over.
Freshness reconnecting(double pose_age_s) {
  Freshness f{pose_age_s, 0.0};
  f.dds_reconnecting = true;
  return f;
}

TEST(ModeMachine, PoseLostWhileReconnectingHoversUpToReconnectHoldThenResumes) {
  ModeMachine sut = flocking_follower();
  sut.update(1.0, reconnecting(kPoseTimeout_s * 2));
  ASSERT_EQ(sut.mode(), Mode::kHold);
  sut.update(1.0 + 4.9, reconnecting(5.0));
  EXPECT_EQ(sut.mode(), Mode::kHold) << "still within the 5 s reconnect hold";
  EXPECT_EQ(sut.action(), Action::kHover);
  sut.update(6.0, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, PoseLostWhileReconnectingLandsAfterReconnectHold) {
  ModeMachine sut = flocking_follower();
  sut.update(1.0, reconnecting(kPoseTimeout_s * 2));
  sut.update(1.0 + 5.0, reconnecting(5.0));
  EXPECT_EQ(sut.mode(), Mode::kLanding);
  EXPECT_EQ(sut.reason(), Reason::kPoseLost);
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

// Link degradation (issue 9 item 13): hold above link_hold_loss_fraction of the state samples
// lost, land link_land_after_s later if it persists, resume at or below link_resume_loss_fraction.
constexpr double kHoldLoss = 0.2;
constexpr double kResumeLoss = 0.15;
constexpr double kLinkLandAfter_s = 3.0;

config::FailsafeParams link_params() {
  config::FailsafeParams p = params();
  p.link_hold_loss_fraction = kHoldLoss;
  p.link_resume_loss_fraction = kResumeLoss;
  p.link_land_after_s = kLinkLandAfter_s;
  return p;
}

Freshness lossy(double loss) { return {0.0, 0.0, loss}; }

TEST(ModeMachine, TenPercentStateLossKeepsFlocking) {
  ModeMachine sut(link_params(), true, kLanding_s);
  sut.on_mission(Mission::kStart, 0.0, fresh());
  for (double t = 0.05; t < 10.0; t += 0.05) sut.update(t, lossy(0.10));
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
  sut.update(10.0, lossy(kHoldLoss));
  EXPECT_EQ(sut.mode(), Mode::kFlocking) << "exactly the threshold is not above it";
}

TEST(ModeMachine, ThirtyPercentStateLossHoldsThenLandsAfterLinkLandAfter) {
  ModeMachine sut(link_params(), true, kLanding_s);
  sut.on_mission(Mission::kStart, 0.0, fresh());
  auto t = sut.update(1.0, lossy(0.30));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->from, Mode::kFlocking);
  EXPECT_EQ(t->to, Mode::kHold);
  EXPECT_EQ(t->reason, Reason::kLinkDegraded);
  EXPECT_EQ(sut.action(), Action::kHoldSeparated) << "a link hold keeps separation";
  EXPECT_FALSE(sut.update(3.9, lossy(0.30)));
  EXPECT_EQ(sut.mode(), Mode::kHold);
  t = sut.update(4.0, lossy(0.30));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->to, Mode::kLanding);
  EXPECT_EQ(t->reason, Reason::kLinkDegraded);
  sut.update(7.0, lossy(0.30));
  EXPECT_EQ(sut.mode(), Mode::kLanded);
}

TEST(ModeMachine, LinkHoldResumesOnlyBelowTheResumeFraction) {
  ModeMachine sut(link_params(), true, kLanding_s);
  sut.on_mission(Mission::kStart, 0.0, fresh());
  sut.update(1.0, lossy(0.25));
  ASSERT_EQ(sut.reason(), Reason::kLinkDegraded);
  sut.update(1.5, lossy(0.18));
  EXPECT_EQ(sut.mode(), Mode::kHold) << "between resume and hold fractions: still holding";
  sut.update(2.0, lossy(0.10));
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
  EXPECT_EQ(sut.reason(), Reason::kNone);
  sut.update(2.5, lossy(0.25));
  ASSERT_EQ(sut.reason(), Reason::kLinkDegraded);
  sut.update(5.4, lossy(0.25));
  EXPECT_EQ(sut.mode(), Mode::kHold) << "the landing timer restarts with the new hold at 2.5 s";
}

TEST(ModeMachine, UnknownLossNeverHolds) {
  ModeMachine sut(link_params(), true, kLanding_s);
  sut.on_mission(Mission::kStart, 0.0, fresh());
  for (double t = 0.05; t < 10.0; t += 0.05) sut.update(t, fresh());
  EXPECT_EQ(sut.mode(), Mode::kFlocking);
}

TEST(ModeMachine, LeaderLostHoldBecomesLinkHoldUnderLoss) {
  ModeMachine sut(link_params(), true, kLanding_s);
  sut.on_mission(Mission::kStart, 0.0, fresh());
  sut.update(1.0, {0.0, 1.0});
  ASSERT_EQ(sut.reason(), Reason::kLeaderLost);
  sut.update(1.1, {0.0, 1.0, 0.5});
  EXPECT_EQ(sut.reason(), Reason::kLinkDegraded);
  sut.update(4.2, {0.0, 1.0, 0.5});
  EXPECT_EQ(sut.mode(), Mode::kLanding);
}

TEST(ModeMachine, PoseLossDuringALinkHoldHoversAndReturnsToTheLinkHold) {
  ModeMachine sut(link_params(), true, kLanding_s);
  sut.on_mission(Mission::kStart, 0.0, fresh());
  sut.update(1.0, lossy(0.3));
  sut.update(1.2, {0.2, 0.0, 0.3});
  EXPECT_EQ(sut.reason(), Reason::kPoseLost);
  EXPECT_EQ(sut.action(), Action::kHover);
  sut.update(1.3, lossy(0.3));
  EXPECT_EQ(sut.mode(), Mode::kHold);
  EXPECT_EQ(sut.reason(), Reason::kLinkDegraded);
  sut.update(4.0, lossy(0.3));
  EXPECT_EQ(sut.mode(), Mode::kLanding) << "the pose blip does not restart the link hold begun at 1.0 s";
}

TEST(SampleLossWindow, CountsSequenceGapsAsLostSamples) {
  SampleLossWindow w(1.5);
  // Stream 2 sends 1..10 every 0.05 s and 3, 6, 9 are lost; stream 3 loses nothing (seq 1..10).
  for (int k = 1; k <= 10; ++k) {
    const double t = 0.05 * k;
    if (k % 3 != 0) w.on_sample(2, k, t);
    w.on_sample(3, k, t);
  }
  // Expected 20, received 17 (stream 2's 1st sample counts as received, nothing before it lost).
  const auto f = w.loss_fraction(0.5, 20);
  ASSERT_TRUE(f);
  EXPECT_NEAR(*f, 3.0 / 20.0, 1e-12);
  EXPECT_FALSE(w.loss_fraction(0.5, 21)) << "too few samples expected to tell";
  EXPECT_FALSE(w.loss_fraction(2.1, 1)) << "everything left the window";
}

TEST(SampleLossWindow, RestartsAndLongSilencesAreNoLoss) {
  SampleLossWindow w(1.0);
  w.on_sample(5, 100, 0.0);
  w.on_sample(5, 100, 0.05);  // a repeat
  w.on_sample(5, 1, 0.1);     // restarted sender
  w.on_sample(5, 2, 0.15);
  w.on_sample(5, 50, 1.5);    // back after 1.35 s of silence: a gone sender, not a lossy link
  EXPECT_EQ(w.loss_fraction(1.5, 1), 0.0);
}

}  // namespace
}  // namespace flock::failsafe
