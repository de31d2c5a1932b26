// VelocityEstimator against the issue's target (issue 9 item 12): 1 mm white position noise at
// 120 Hz on each axis (seeded generator), a vehicle at rest that starts a 0.2 m/s ramp along x:
// <= 1 cm/s RMS velocity error on each axis on the ramp and <= 50 ms lag, met by the default
// filter (quiet process noise 0.001 m^2/s^3 plus the manoeuvre detector). Lag is the mean delay of
// the velocity step response, integral of (v_true - v_est) dt / 0.2 m/s over the ramp. Reference
// figures come from a separate Python re-implementation of the same filter (numpy, same
// recursion, other random streams): 0.42-0.46 cm/s and 12-18 ms with the detector, 74-81 ms
// without it; at rest, 2 mm of real noise against 1 mm configured: 0.88 cm/s with the detector,
// 0.87 without. The agents' old estimator (finite differences averaged with a weight of 0.5,
// kVelocityFilter) gives about 7 cm/s RMS per axis on the same data, so the RMS check fails for it.
#include "flock/core/velocity_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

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

/// The process noise that meets both targets without the manoeuvre detector (docs/mocap.md).
constexpr double kFastPsd = 0.007;

VelocityEstimatorParams without_detector(double psd = VelocityEstimatorParams{}.acceleration_psd_m2ps3) {
  return VelocityEstimatorParams{.acceleration_psd_m2ps3 = psd, .manoeuvre_nis_ratio = 0.0};
}

RampResult fly_ramp(unsigned seed, double noise_m, double drop_fraction = 0.0,
                    const VelocityEstimatorParams& params = VelocityEstimatorParams{}) {
  VelocityEstimator sut{params};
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
    const auto r = fly_ramp(seed, kNoiseM);
    EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 0.01) << "seed " << seed;
    EXPECT_LE(r.lag_s, 0.05) << "seed " << seed;
    EXPECT_GT(r.lag_s, 0.0) << "seed " << seed;  // a causal filter lags
    std::printf("seed %u: RMS velocity error x %.2f y %.2f z %.2f cm/s, lag %.1f ms\n", seed,
                100 * r.rms_velocity_error_mps.x(), 100 * r.rms_velocity_error_mps.y(),
                100 * r.rms_velocity_error_mps.z(), 1e3 * r.lag_s);
  }
}

TEST(VelocityEstimator, WithoutTheDetectorQuietGainsLagAndFastGainsAreNoisy) {
  // Why the detector: one fixed process noise buys low noise with lag (0.001) or a short lag with
  // twice the noise (0.007); with the detector the default has the noise of the first and a lag
  // below the second's.
  for (const unsigned seed : {1U, 2U, 3U, 42U}) {
    const auto quiet = fly_ramp(seed, kNoiseM, 0.0, without_detector());
    const auto fast = fly_ramp(seed, kNoiseM, 0.0, without_detector(kFastPsd));
    const auto both = fly_ramp(seed, kNoiseM);
    EXPECT_GT(quiet.lag_s, 0.065) << "seed " << seed;
    EXPECT_LE(quiet.rms_velocity_error_mps.maxCoeff(), 0.005) << "seed " << seed;
    EXPECT_GT(fast.rms_velocity_error_mps.maxCoeff(), 0.008) << "seed " << seed;
    EXPECT_LE(fast.lag_s, 0.055) << "seed " << seed;
    EXPECT_LE(both.rms_velocity_error_mps.maxCoeff(), 1.05 * quiet.rms_velocity_error_mps.maxCoeff()) << "seed " << seed;
    EXPECT_LT(both.lag_s, fast.lag_s) << "seed " << seed;
    std::printf("seed %u: lag %.1f / %.1f / %.1f ms, RMS %.2f / %.2f / %.2f cm/s (quiet / fast / detector)\n", seed,
                1e3 * quiet.lag_s, 1e3 * fast.lag_s, 1e3 * both.lag_s, 100 * quiet.rms_velocity_error_mps.maxCoeff(),
                100 * fast.rms_velocity_error_mps.maxCoeff(), 100 * both.rms_velocity_error_mps.maxCoeff());
  }
}

/// RMS velocity (per axis) of a body at rest under true_noise_m of white noise for duration_s,
/// and the share of updates made with the manoeuvre process noise.
std::pair<double, double> at_rest(unsigned seed, double true_noise_m, const VelocityEstimatorParams& params,
                                  double duration_s = 120.0) {
  VelocityEstimator sut{params};
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, true_noise_m);
  double sq = 0.0;
  int n = 0;
  const auto frames = static_cast<int>(duration_s * kRateHz);
  for (int k = 0; k < frames; ++k) {
    EXPECT_TRUE(sut.update(k * kPeriodS, Vec3(noise(rng), noise(rng), noise(rng))));
    if (k > kRateHz) {
      sq += sut.velocity_mps().squaredNorm() / 3.0;
      ++n;
    }
  }
  return {std::sqrt(sq / n), static_cast<double>(sut.manoeuvre_updates()) / frames};
}

TEST(VelocityEstimator, ABodyAtRestKeepsTheQuietFiltersNoise) {
  for (const unsigned seed : {1U, 2U}) {
    const auto [rms_mps, share] = at_rest(seed, kNoiseM, VelocityEstimatorParams{});
    const auto [quiet_mps, none] = at_rest(seed, kNoiseM, without_detector());
    EXPECT_EQ(none, 0.0);
    EXPECT_LE(share, 1e-3) << "seed " << seed;  // false manoeuvres on pure noise
    EXPECT_LE(rms_mps, 1.05 * quiet_mps) << "seed " << seed;
  }
}

TEST(VelocityEstimator, ACameraNoisierThanConfiguredIsNotAManoeuvre) {
  // Motive at 2 mm while the filter is told 1 mm: the long-run NIS level follows the camera, so the
  // detector does not fire on the noise itself (a fixed chi-square threshold would fire on about a
  // third of the updates, and the velocity noise would grow fourfold).
  for (const unsigned seed : {1U, 2U}) {
    const auto [rms_mps, share] = at_rest(seed, 2e-3, VelocityEstimatorParams{});
    const auto [quiet_mps, none] = at_rest(seed, 2e-3, without_detector());
    EXPECT_LE(share, 0.01) << "seed " << seed;
    EXPECT_LE(rms_mps, 1.2 * quiet_mps) << "seed " << seed;
  }
}

TEST(VelocityEstimator, AQuieterCameraFollowsAStepToo) {
  for (const unsigned seed : {1U, 2U}) {
    const auto r = fly_ramp(seed, 0.3e-3);
    EXPECT_LE(r.lag_s, 0.05) << "seed " << seed;
    EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 0.003) << "seed " << seed;
  }
}

TEST(VelocityEstimator, NoiseFreeRampIsTrackedExactly) {
  const auto r = fly_ramp(1, 1e-12);
  EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 1e-4);  // a constant-velocity filter has no ramp bias
  EXPECT_LE(r.lag_s, 0.05);
}

TEST(VelocityEstimator, DroppedFramesKeepTheEstimateClose) {
  // 20 % of the frames lost at random: the filter uses the real interval between fixes.
  const auto r = fly_ramp(7, kNoiseM, 0.2);
  EXPECT_LE(r.rms_velocity_error_mps.maxCoeff(), 0.012);
  EXPECT_LE(r.lag_s, 0.06);
}

TEST(VelocityEstimator, SteadyStateGainsMatchAnIndependentComputation) {
  // Riccati recursion of the constant-velocity model, iterated by hand in a separate script
  // (T = 1/120 s, sigma = 1 mm, q = 0.007 m^2/s^3): alpha = 0.300, beta = 0.0532.
  const auto g = steady_state_gains(VelocityEstimatorParams{.acceleration_psd_m2ps3 = kFastPsd}, kRateHz);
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
  p.manoeuvre_nis_ratio = 0.5;  // a ratio <= 1 would call every update a manoeuvre
  r = validate(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "manoeuvre_nis_ratio");
  p = VelocityEstimatorParams{};
  p.max_speed_mps = std::nan("");
  r = validate(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "max_speed_mps");
  EXPECT_THROW(VelocityEstimator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace flock::core
