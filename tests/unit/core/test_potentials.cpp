// Potentials, desired distance, candidate set and the fast acos: expected values by hand from
// the paper's formulas (algorithm.md §3–§4), computed independently of the code under test.
#include "flock/core/candidates.hpp"
#include "flock/core/detail/fast_math.hpp"
#include "flock/core/potentials.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace flock::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Potentials, AttractionRepulsionMatchesHandValues) {
  const MrfParams sut;  // a = 8, b = 10, k_a = 1.5, k_r = 0.2
  // -8·e^(-0.5/1.5) + 10·e^(-0.5/0.2) = -5.732250 + 0.820850
  EXPECT_NEAR(attraction_repulsion(sut, 0.5), -4.911400498, 1e-9);
  EXPECT_NEAR(attraction_repulsion(sut, 0.0), 2.0, 1e-12);  // b − a: finite at contact
}

TEST(Potentials, DesiredDistanceIsTheMinimumForBothTables) {
  const MrfParams sim;
  const MrfParams exp = paper_experiment_params();
  EXPECT_NEAR(sim.desired_distance_m(), 0.5165, 1e-3);
  EXPECT_NEAR(exp.desired_distance_m(), 0.6381, 1e-3);
  const double d_t = sim.desired_distance_m();
  EXPECT_LT(attraction_repulsion(sim, d_t), attraction_repulsion(sim, d_t - 0.01));
  EXPECT_LT(attraction_repulsion(sim, d_t), attraction_repulsion(sim, d_t + 0.01));
}

TEST(Potentials, AlignmentGrowsWithTravelAndAngle) {
  const MrfParams sut;  // t_p = 0.15, k_l = 4
  // |v_i|·t_p = 0.03 m, Δθ = π/2: exp(0.03·π/2 / 4)
  EXPECT_NEAR(alignment(sut, Vec3(0.2, 0, 0), Vec3(0, 0.2, 0)), 1.0118506414, 1e-9);
  EXPECT_DOUBLE_EQ(alignment(sut, Vec3(0.2, 0, 0), Vec3(0.5, 0, 0)), 1.0);  // aligned
  EXPECT_DOUBLE_EQ(alignment(sut, Vec3::Zero(), Vec3(0, 0.2, 0)), 1.0);     // zero speed: angle 0
}

TEST(Potentials, InputCostPenalisesMagnitudeAndTurning) {
  const MrfParams sut;  // k_c = 7, k_d = 15
  // e^(0.14/7) + e^((π/2)/15)
  EXPECT_NEAR(input_cost(sut, Vec3(0.14, 0, 0), Vec3(0, 0.14, 0)), 2.1306007230, 1e-9);
  // no previous input: the turn angle is 0 by convention
  EXPECT_NEAR(input_cost(sut, Vec3(0.14, 0, 0), Vec3::Zero()), 2.0202013400, 1e-9);
}

TEST(Potentials, VelocityCostPenalisesDifferenceToLeader) {
  const MrfParams sut;  // k_v = 2
  EXPECT_NEAR(velocity_cost(sut, Vec3(0.3, 0, 0), Vec3(0.2, 0, 0)), 1.0512710964, 1e-9);
}

TEST(Potentials, AngleConventionForZeroVectorsAndClamping) {
  EXPECT_DOUBLE_EQ(angle_between_rad(Vec3::Zero(), Vec3(1, 0, 0)), 0.0);
  EXPECT_NEAR(angle_between_rad(Vec3(1, 0, 0), Vec3(-1, 0, 0)), kPi, 1e-12);
  EXPECT_NEAR(angle_between_rad(Vec3(1, 1e-17, 0), Vec3(1, 0, 0)), 0.0, 1e-12);  // cos slightly > 1
}

TEST(Potentials, SeparationEnergyIsPsiAOrThePenaltyBelowTwoCollisionRadii) {
  const MrfParams sut;  // r_coll = 0.12: 2·r_coll = 0.24 m, penalty 1e4
  EXPECT_NEAR(separation_energy(sut, 0.5), -4.911400498, 1e-9);
  EXPECT_DOUBLE_EQ(separation_energy(sut, 0.2), 1.0e4);
  EXPECT_DOUBLE_EQ(separation_energy(sut, 0.0), 1.0e4);
  // −8·e^(−0.25/1.5) + 10·e^(−0.25/0.2) = −6.771854 + 2.865048
  EXPECT_NEAR(separation_energy(sut, 0.25), -3.906806, 1e-6);
}

// The MRF step evaluates the same templates on arrays: double for the unary terms, float for the
// pair tables. Their elements must be the hand values above (floats within float rounding).
TEST(Potentials, ArrayFormsGiveTheHandValuesInDoubleAndFloat) {
  const MrfParams p;
  const Eigen::ArrayXd d_m = (Eigen::ArrayXd(4) << 0.5, 0.2, 0.25, 0.0).finished();
  Eigen::ArrayXd sep_d;
  separation_energy(PairPotential<double>(p), d_m, sep_d);
  Eigen::ArrayXf sep_f;
  const Eigen::ArrayXf d_f = d_m.cast<float>();
  separation_energy(PairPotential<float>(p), d_f, sep_f);
  const double hand[] = {-4.911400498, 1.0e4, -3.906806, 1.0e4};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(sep_d(i), hand[i], 1e-6) << "double, d = " << d_m(i);
    EXPECT_NEAR(sep_f(i), hand[i], 1e-4 * std::max(1.0, std::abs(hand[i]))) << "float, d = " << d_m(i);
  }
  // Ψ_align at |v| = 0.2 m/s, Δθ = π/2, t_p = 0.15, k_l = 4: exp(0.03·π/2 / 4) = 1.0118506414
  const PairPotential<float> kf(p);
  const Eigen::ArrayXf speed = Eigen::ArrayXf::Constant(3, 0.2f);
  const Eigen::ArrayXf angle = Eigen::ArrayXf::Constant(3, static_cast<float>(kPi / 2));
  const Eigen::ArrayXf align = alignment_from_angle(angle, alignment_rate_per_rad(kf, speed));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(align(i), 1.0118506414, 1e-6);
  // Ψ_acc terms and Ψ_vel elementwise: e^(0.14/7) = 1.0202013400, e^((π/2)/15) = 1.1104, e^(0.1/2)
  const Eigen::ArrayXd one = Eigen::ArrayXd::Ones(2);
  const Eigen::ArrayXd mag = input_magnitude_cost(p, 0.14 * one);
  const Eigen::ArrayXd turn = input_turn_cost(p, kPi / 2 * one);
  const Eigen::ArrayXd vel = velocity_error_cost(p, 0.1 * one);
  EXPECT_NEAR(mag(1), 1.0202013400, 1e-9);
  EXPECT_NEAR(mag(1) + turn(1), 2.1306007230, 1e-9);
  EXPECT_NEAR(vel(1), 1.0512710964, 1e-9);
}

TEST(Candidates, PaperSetHas31InputsWithZeroFirst) {
  const MrfParams p;  // u_max 0.7, Δu 0.14, n_a 6
  const auto sut = make_candidates(p);
  ASSERT_EQ(sut.size(), 31u);
  EXPECT_EQ(magnitude_count(p), 5);
  EXPECT_EQ(sut[0], Vec3::Zero());
  // j = 1, θ = π/3: Δu·[sin, cos] = 0.14·[0.866025, 0.5]
  EXPECT_NEAR(sut[1].x(), 0.14 * std::sqrt(3.0) / 2, 1e-12);
  EXPECT_NEAR(sut[1].y(), 0.07, 1e-12);
  // j = 6, θ = 2π: straight along +y; last entry is u_max along +y
  EXPECT_NEAR(sut[6].y(), 0.14, 1e-12);
  EXPECT_NEAR(sut[30].y(), 0.7, 1e-12);
  for (std::size_t i = 1; i < sut.size(); ++i) EXPECT_GE(sut[i].norm(), sut[i - 1].norm() - 1e-12);
}

TEST(Candidates, ThreeDimensionalSetCountsRingsAndPoles) {
  MrfParams p;
  p.dimension = 3;
  p.direction_count = 8;
  p.elevation_count = 3;
  const auto sut = make_candidates(p);
  EXPECT_EQ(sut.size(), 1u + 5u * (8u * 3u + 2u));  // 131
  for (const auto& u : sut) EXPECT_LE(u.norm(), 0.7 + 1e-12);
}

TEST(Candidates, PredictionIsTheEulerStep) {
  const auto sut = predict(Vec3(1, 2, 0), Vec3(0.2, 0, 0), Vec3(0, 0.7, 0), 0.5);
  EXPECT_NEAR(sut.position_m.x(), 1.1, 1e-12);            // 1 + 0.2·0.5
  EXPECT_NEAR(sut.position_m.y(), 2.0 + 0.0875, 1e-12);   // 2 + 0.7·0.25/2
  EXPECT_NEAR(sut.velocity_mps.y(), 0.35, 1e-12);          // 0.7·0.5
}

TEST(FastAcos, MatchesStdAcosOverTheRange) {
  Eigen::ArrayXd x = Eigen::ArrayXd::LinSpaced(20001, -1.0, 1.0);
  Eigen::ArrayXd sut(x.size());
  detail::fast_acos(x, sut);
  for (Eigen::Index i = 0; i < x.size(); ++i) EXPECT_NEAR(sut(i), std::acos(x(i)), 5e-8) << x(i);
}

// The float exps of the pair tables against std::exp in double. 20 001 values: the last one
// goes through the functors' one-value path (Eigen's scalar tail), the others through packets.
TEST(FastExp, WithinThreeUlpOfStdExpAndClampedToNormalFloats) {
  const Eigen::ArrayXf x = Eigen::ArrayXf::LinSpaced(20001, -86.0f, 88.0f);
  const Eigen::ArrayXf sut = detail::fast_exp(x);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double expected = std::exp(static_cast<double>(x(i)));
    EXPECT_NEAR(sut(i) / expected, 1.0, 3.0 * 0x1p-24) << x(i);
  }
  // Outside [−86, 88] the clamp's values: positive and normal below, finite above.
  const Eigen::ArrayXf far = (Eigen::ArrayXf(2) << -1000.0f, 1000.0f).finished();
  const Eigen::ArrayXf clamped = detail::fast_exp(far);
  EXPECT_NEAR(clamped(0) / std::exp(-86.0), 1.0, 3.0 * 0x1p-24);
  EXPECT_TRUE(std::isnormal(clamped(0)));
  EXPECT_NEAR(clamped(1) / std::exp(88.0), 1.0, 3.0 * 0x1p-24);
  EXPECT_TRUE(std::isfinite(clamped(1)));
}

TEST(FastExp, SmallExpWithinTwoUlpOfStdExpOnItsRange) {
  const Eigen::ArrayXf z = Eigen::ArrayXf::LinSpaced(20001, 0.0f, detail::kSmallExpMax);
  const Eigen::ArrayXf sut = detail::SmallExp{}(z);
  for (Eigen::Index i = 0; i < z.size(); ++i)
    EXPECT_NEAR(sut(i) / std::exp(static_cast<double>(z(i))), 1.0, 2.0 * 0x1p-24) << z(i);
  // Ψ_align by the same template with SmallExp: the hand value of ArrayFormsGiveTheHandValues...
  const PairPotential<float> kf{MrfParams{}};
  const Eigen::ArrayXf speed = Eigen::ArrayXf::Constant(3, 0.2f);
  const Eigen::ArrayXf angle = Eigen::ArrayXf::Constant(3, static_cast<float>(kPi / 2));
  const Eigen::ArrayXf align = alignment_from_angle(angle, alignment_rate_per_rad(kf, speed), detail::SmallExp{});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(align(i), 1.0118506414, 1e-6);
}

}  // namespace
}  // namespace flock::core
