// VelocityEstimator against the issue's target (issue 9 item 12): 1 mm white position noise at
// 120 Hz on each axis (seeded generator), a vehicle at rest that starts a 0.2 m/s ramp along x:
// <= 1 cm/s RMS velocity error on each axis on the ramp and <= 50 ms lag, met with a process noise
// of 0.007 m^2/s^3; the default (0.001) trades lag for less noise, which the flight needs. Lag is the mean delay of the velocity step response,
// integral of (v_true - v_est) dt / 0.2 m/s over the ramp. The agents' old estimator (finite
// differences averaged with a weight of 0.5, kVelocityFilter) gives about 7 cm/s RMS per axis on the
// same data (checked in a separate script), so the RMS check fails for it.
#include "flock/core/velocity_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace flock::core {
namespace {

constexpr double kRateHz = 120.0;
constexpr double kPeriodS = 1.0 / kRateHz;
constexpr double kNoiseM = 1e-3;
constexpr double kRampMps = 0.2;
constexpr double kRampStartS = 2.0;
constexpr double kEndS = 12.0;

struct RampResult {
  Vec3 rms_velocity_error_mps = Vec3::Zero();  ///< per axis, over the ramp from 1 s after its start
  double lag_s = 0.0;                   ///< mean delay of the velocity step response
  double max_speed_mps = 0.0;
};

/// The issue's process noise: the one setting that meets both of its targets (docs/mocap.md).
constexpr double kIssuePsd = 0.007;

RampResult fly_ramp(unsigned seed, double noise_m, double drop_fraction = 0.0,
                    double psd = VelocityEstimatorParams{}.acceleration_psd_m2ps3) {
  VelocityEstimator sut{VelocityEstimatorParams{.acceleration_psd_m2ps3 = psd}};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  std::uniform_real_distribution<double> drop(0.0, 1.0);
  const Vec3 dir = Vec3::UnitX();
  RampResult r;
  Vec3 sq = Vec3::Zero();
  int n = 0;
  double lag_integral_m = 0.0;
  const auto frames = static_cast<int>(kEndS * kRateHz);
  for (int k = 0; k <= frames; ++k) {
    const double t = k * kPeriodS;
    const double along = t >= kRampStartS ? kRampMps * (t - kRampStartS) : 0.0;
    const Vec3 truth = Vec3(1.0, -2.0, 1.0) + dir * along;
    const Vec3 fix = truth + Vec3(noise(rng), noise(rng), noise(rng));
    if (drop_fraction > 0.0 && drop(rng) < drop_fraction) continue;
    EXPECT_TRUE(sut.update(t, fix));
    const Vec3 v_true = t >= kRampStartS ? Vec3(dir * kRampMps) : Vec3::Zero();
    r.max_speed_mps = std::max(r.max_speed_mps, sut.velocity_mps().norm());
    if (t >= kRampStartS) lag_integral_m += (kRampMps - sut.velocity_mps().dot(dir)) * kPeriodS;
    if (t >= kRampStartS + 1.0) {
      sq += (sut.velocity_mps() - v_true).cwiseAbs2();
      ++n;
    }
  }
  r.rms_velocity_error_mps = (sq / n).cwiseSqrt();
  r.lag_s = lag_integral_m / kRampMps;
  return r;
}

TEST(VelocityEstimator, MeetsTheIssueTargetWith1mmNoiseAt120Hz) {
  for (const unsigned seed : {1U, 2U, 3U, 42U}) {
    const auto r = fly_ramp(seed, kNoiseM, 0.0, kIssuePsd);
    EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 0.01) << "seed " << seed;
    EXPECT_LE(r.lag_s, 0.05) << "seed " << seed;
    EXPECT_GT(r.lag_s, 0.0) << "seed " << seed;  // a causal filter lags
    std::printf("seed %u: RMS velocity error x %.2f y %.2f z %.2f cm/s, lag %.1f ms\n", seed,
                100 * r.rms_velocity_error_mps.x(), 100 * r.rms_velocity_error_mps.y(),
                100 * r.rms_velocity_error_mps.z(), 1e3 * r.lag_s);
  }
}

TEST(VelocityEstimator, FlightDefaultTradesLagForLessNoise) {
  // The default process noise (0.001 m^2/s^3), chosen because the 5-vehicle flight forms with 1 mm
  // of noise only when the velocities are this quiet (docs/mocap.md). An independent scalar
  // re-implementation of the same recursion (a separate script) gives 0.42 cm/s; the lag measured here is 72-80 ms.
  for (const unsigned seed : {1U, 2U, 3U, 42U}) {
    const auto r = fly_ramp(seed, kNoiseM);
    EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 0.005) << "seed " << seed;
    EXPECT_LE(r.lag_s, 0.09) << "seed " << seed;
    EXPECT_GT(r.lag_s, 0.05) << "seed " << seed;  // the price: more lag than the issue's target
    std::printf("seed %u (default psd): RMS velocity error x %.2f y %.2f z %.2f cm/s, lag %.1f ms\n", seed,
                100 * r.rms_velocity_error_mps.x(), 100 * r.rms_velocity_error_mps.y(),
                100 * r.rms_velocity_error_mps.z(), 1e3 * r.lag_s);
  }
}

TEST(VelocityEstimator, NoiseFreeRampIsTrackedExactly) {
  const auto r = fly_ramp(1, 1e-12, 0.0, kIssuePsd);
  EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 1e-4);  // a constant-velocity filter has no ramp bias
  EXPECT_LE(r.lag_s, 0.05);
}

TEST(VelocityEstimator, DroppedFramesKeepTheEstimateClose) {
  // 20 % of the frames lost at random: the filter uses the real interval between fixes.
  const auto r = fly_ramp(7, kNoiseM, 0.2, kIssuePsd);
  EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 0.012);
  EXPECT_LE(r.lag_s, 0.06);
}

TEST(VelocityEstimator, SteadyStateGainsMatchAnIndependentComputation) {
  // Riccati recursion of the constant-velocity model, iterated by hand in a separate script
  // (T = 1/120 s, sigma = 1 mm, q = 0.007 m^2/s^3): alpha = 0.300, beta = 0.0532.
  const auto g = steady_state_gains(VelocityEstimatorParams{.acceleration_psd_m2ps3 = kIssuePsd}, kRateHz);
  EXPECT_NEAR(g.alpha, 0.300, 0.002);
  EXPECT_NEAR(g.beta, 0.0532, 0.0005);
}

TEST(VelocityEstimator, AJumpIsClampedToMaxSpeed) {
  VelocityEstimatorParams p;
  p.max_speed_mps = 2.0;
  VelocityEstimator sut{p};
  for (int k = 0; k < 120; ++k) ASSERT_TRUE(sut.update(k * kPeriodS, Vec3::Zero()));
  ASSERT_TRUE(sut.update(120 * kPeriodS, Vec3(1.0, 0.0, 0.0)));  // a 1 m marker swap
  EXPECT_LE(sut.velocity_mps().norm(), 2.0 + 1e-12);
  EXPECT_GT(sut.velocity_mps().x(), 1.0);  // it did move the estimate (no gate here)
}

TEST(VelocityEstimator, StampThatDoesNotAdvanceIsRefused) {
  VelocityEstimator sut{VelocityEstimatorParams{}};
  ASSERT_TRUE(sut.update(1.0, Vec3(1.0, 1.0, 1.0)));
  ASSERT_TRUE(sut.update(1.0 + kPeriodS, Vec3(1.001, 1.0, 1.0)));
  const Vec3 v = sut.velocity_mps();
  EXPECT_FALSE(sut.update(1.0 + kPeriodS, Vec3(5.0, 5.0, 5.0)));
  EXPECT_FALSE(sut.update(0.5, Vec3(5.0, 5.0, 5.0)));
  EXPECT_FALSE(sut.update(std::nan(""), Vec3(5.0, 5.0, 5.0)));
  EXPECT_FALSE(sut.update(2.0, Vec3(std::nan(""), 5.0, 5.0)));
  EXPECT_EQ(sut.velocity_mps(), v);
}

TEST(VelocityEstimator, GapStartsANewTrackAndResetForgets) {
  VelocityEstimatorParams p;
  p.reinit_after_s = 0.5;
  VelocityEstimator sut{p};
  for (int k = 0; k < 60; ++k) ASSERT_TRUE(sut.update(k * kPeriodS, Vec3(0.3 * k * kPeriodS, 0.0, 0.0)));
  EXPECT_NEAR(sut.velocity_mps().x(), 0.3, 0.01);
  ASSERT_TRUE(sut.predict(59 * kPeriodS + 0.4).has_value());
  EXPECT_NEAR(sut.predict(59 * kPeriodS + 0.4)->x(), 0.3 * (59 * kPeriodS + 0.4), 0.005);
  EXPECT_FALSE(sut.predict(59 * kPeriodS + 0.6).has_value());
  ASSERT_TRUE(sut.update(59 * kPeriodS + 0.6, Vec3(2.0, 0.0, 0.0)));
  EXPECT_EQ(sut.velocity_mps(), Vec3::Zero());
  EXPECT_EQ(sut.position_m(), Vec3(2.0, 0.0, 0.0));
  sut.reset();
  EXPECT_FALSE(sut.initialised());
  EXPECT_FALSE(sut.predict(10.0).has_value());
  ASSERT_TRUE(sut.update(0.0, Vec3(-1.0, 0.0, 0.0)));  // a reset track accepts any stamp
  EXPECT_EQ(sut.position_m(), Vec3(-1.0, 0.0, 0.0));
}

TEST(VelocityEstimator, BadParamsNameTheField) {
  VelocityEstimatorParams p;
  p.position_noise_m = 0.0;
  auto r = validate(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "position_noise_m");
  p = VelocityEstimatorParams{};
  p.max_speed_mps = std::nan("");
  r = validate(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "max_speed_mps");
  EXPECT_THROW(VelocityEstimator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace flock::core
