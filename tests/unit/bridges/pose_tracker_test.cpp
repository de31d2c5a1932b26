// PoseTracker (issue 9 item 4): frames must advance in frame number and time, a frozen body is
// untracked, a 1 m jump is gated out. Expected values come from the issue and the parameters
// (gate = jump_gate_m + max_speed_mps * frame interval), not from the code under test.
#include "flock/mocap/pose_tracker.hpp"

#include <gtest/gtest.h>

namespace flock::mocap {
namespace {

constexpr double kPeriodS = 1.0 / 120.0;
constexpr std::array<double, 4> kLevel{0.0, 0.0, 0.0, 1.0};

// A body hovering at (1, 2, 1) m with a deterministic sub-millimetre wobble, as a live solve has.
core::Vec3 hover(int k) { return core::Vec3(1.0 + 3e-4 * ((k * 7) % 5 - 2), 2.0 + 2e-4 * ((k * 3) % 4 - 1.5), 1.0); }

TEST(PoseTracker, RepeatedOrStaleFramesAreRefused) {
  PoseTracker sut{PoseTrackerParams{}};
  EXPECT_EQ(sut.accept_frame(100, 10.0, 0.0), FrameVerdict::kAccepted);
  EXPECT_EQ(sut.accept_frame(100, 10.0, 0.01), FrameVerdict::kFrameNumberNotAdvancing);  // frozen Motive
  EXPECT_EQ(sut.accept_frame(99, 10.1, 0.02), FrameVerdict::kFrameNumberNotAdvancing);   // replayed
  EXPECT_EQ(sut.accept_frame(101, 10.0, 0.03), FrameVerdict::kTimeNotAdvancing);
  EXPECT_EQ(sut.accept_frame(102, std::nan(""), 0.04), FrameVerdict::kTimeNotAdvancing);
  EXPECT_EQ(sut.accept_frame(101, 10.0 + kPeriodS, 0.05), FrameVerdict::kAccepted);
}

TEST(PoseTracker, AStreamThatRestartsIsTakenAfterStreamRestartS) {
  PoseTrackerParams p;
  p.stream_restart_s = 0.5;
  PoseTracker sut{p};
  ASSERT_EQ(sut.accept_frame(5000, 40.0, 0.0), FrameVerdict::kAccepted);
  EXPECT_EQ(sut.accept_frame(1, 0.01, 0.4), FrameVerdict::kFrameNumberNotAdvancing);  // Motive restarted
  EXPECT_EQ(sut.accept_frame(2, 0.02, 0.51), FrameVerdict::kAccepted);              // 0.5 s without a frame
}

TEST(PoseTracker, AStallKeepsTheTracksAndTheirJumpGate) {
  PoseTrackerParams p;
  p.frozen_body_s = 0.0;
  PoseTracker sut{p};
  int k = 0;
  for (; k < 120; ++k) {
    ASSERT_EQ(sut.accept_frame(k, k * kPeriodS, k * kPeriodS), FrameVerdict::kAccepted);
    ASSERT_EQ(sut.update_body(3, k * kPeriodS, hover(k), kLevel).verdict, BodyVerdict::kTracked);
  }
  ASSERT_EQ(sut.update_body(3, k * kPeriodS, hover(k) + core::Vec3(1.0, 0.0, 0.0), kLevel).verdict,
            BodyVerdict::kJump);
  ++k;
  // The bridge stalls for 0.8 s (a loaded host), then gets the next frames: they still advance.
  ASSERT_EQ(sut.accept_frame(k, k * kPeriodS, k * kPeriodS + 0.8), FrameVerdict::kAccepted);
  EXPECT_EQ(sut.update_body(3, k * kPeriodS, hover(k) + core::Vec3(1.0, 0.0, 0.0), kLevel).verdict,
            BodyVerdict::kJump);
}

TEST(PoseTracker, AFrameRepeatedForEverIsNeverTakenAsARestart) {
  PoseTrackerParams p;
  p.stream_restart_s = 0.5;
  PoseTracker sut{p};
  ASSERT_EQ(sut.accept_frame(3040, 26.2, 0.0), FrameVerdict::kAccepted);
  for (int k = 1; k < 600; ++k) {  // 5 s of a hung Motive at 120 Hz
    ASSERT_NE(sut.accept_frame(3040, 26.2, k / 120.0), FrameVerdict::kAccepted) << k;
  }
  EXPECT_EQ(sut.accept_frame(3041, 26.21, 5.0), FrameVerdict::kAccepted);  // Motive moves on
}

TEST(PoseTracker, FrozenBodyIsUntrackedUntilItMovesAgain) {
  PoseTrackerParams p;
  p.frozen_body_s = 0.25;
  PoseTracker sut{p};
  int k = 0;
  for (; k < 60; ++k) {
    ASSERT_EQ(sut.update_body(3, k * kPeriodS, hover(k), kLevel).verdict, BodyVerdict::kTracked);
  }
  const core::Vec3 frozen = hover(k);
  const double frozen_from_s = k * kPeriodS;
  int tracked_while_frozen = 0;
  for (; k < 120; ++k) {
    const auto u = sut.update_body(3, k * kPeriodS, frozen, kLevel);
    if (k * kPeriodS - frozen_from_s < 0.25 - 1e-9) {
      EXPECT_EQ(u.verdict, BodyVerdict::kTracked) << k;
      ++tracked_while_frozen;
    } else {
      EXPECT_EQ(u.verdict, BodyVerdict::kFrozen) << k;
    }
  }
  EXPECT_EQ(tracked_while_frozen, 30);  // 0.25 s at 120 Hz
  EXPECT_EQ(sut.update_body(3, k * kPeriodS, frozen + core::Vec3(1e-4, 0.0, 0.0), kLevel).verdict,
            BodyVerdict::kTracked);
}

TEST(PoseTracker, FrozenCheckCanBeTurnedOff) {
  PoseTrackerParams p;
  p.frozen_body_s = 0.0;
  PoseTracker sut{p};
  for (int k = 0; k < 240; ++k) {
    ASSERT_EQ(sut.update_body(1, k * kPeriodS, core::Vec3(0.0, 0.0, 1.0), kLevel).verdict, BodyVerdict::kTracked);
  }
}

TEST(PoseTracker, OneMetreJumpIsGatedAndTheVelocityStaysSane) {
  PoseTrackerParams p;  // gate 0.1 m + 5 m/s * dt
  p.frozen_body_s = 0.0;
  PoseTracker sut{p};
  int k = 0;
  for (; k < 120; ++k) ASSERT_EQ(sut.update_body(2, k * kPeriodS, hover(k), kLevel).verdict, BodyVerdict::kTracked);
  const auto u = sut.update_body(2, k * kPeriodS, hover(k) + core::Vec3(1.0, 0.0, 0.0), kLevel);
  EXPECT_EQ(u.verdict, BodyVerdict::kJump);
  EXPECT_NEAR(u.jump_m, 1.0, 0.01);
  EXPECT_NEAR(u.gate_m, 0.1 + 5.0 * kPeriodS, 1e-9);
  ++k;
  // A one-frame swap: the next fix is back on the track and its velocity is that of a hover.
  const auto back = sut.update_body(2, k * kPeriodS, hover(k), kLevel);
  EXPECT_EQ(back.verdict, BodyVerdict::kTracked);
  EXPECT_LT(back.velocity_mps.norm(), 0.05);
}

TEST(PoseTracker, APersistentJumpStartsANewTrackAfterReinitS) {
  PoseTrackerParams p;
  p.frozen_body_s = 0.0;
  p.estimator.reinit_after_s = 1.0;
  PoseTracker sut{p};
  int k = 0;
  for (; k < 120; ++k) ASSERT_EQ(sut.update_body(2, k * kPeriodS, hover(k), kLevel).verdict, BodyVerdict::kTracked);
  const double last_good_s = (k - 1) * kPeriodS;
  for (;; ++k) {
    const auto u = sut.update_body(2, k * kPeriodS, hover(k) + core::Vec3(1.0, 0.0, 0.0), kLevel);
    if (k * kPeriodS - last_good_s <= 1.0) {
      ASSERT_EQ(u.verdict, BodyVerdict::kJump) << k;
    } else {
      EXPECT_EQ(u.verdict, BodyVerdict::kTracked);
      EXPECT_TRUE(u.track_restarted);
      EXPECT_EQ(u.velocity_mps, core::Vec3::Zero());
      break;
    }
  }
}

TEST(PoseTracker, BadParamsNameTheField) {
  PoseTrackerParams p;
  p.jump_gate_m = -1.0;
  auto r = validate(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "jump_gate_m");
  EXPECT_NE(r.error().message.find("-1"), std::string::npos);
  p = PoseTrackerParams{};
  p.estimator.position_noise_m = 0.0;
  r = validate(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "position_noise_m");
  p = PoseTrackerParams{};
  p.frozen_body_s = std::nan("");
  EXPECT_FALSE(validate(p).has_value());
}

}  // namespace
}  // namespace flock::mocap
