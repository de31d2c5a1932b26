// MrfController behaviour: feasibility, braking, screening sign, convergence, smoothing and
// clamping, validation. Expected values are worked out by hand in each test's comment.
#include "flock/core/mrf_controller.hpp"
#include "flock/core/potentials.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace flock::core {
namespace {

VehicleState at(int id, Vec3 p, Vec3 v = Vec3::Zero(), Vec3 u_last = Vec3::Zero()) {
  VehicleState s;
  s.id = id;
  s.position_m = p;
  s.velocity_mps = v;
  s.last_input_mps2 = u_last;
  return s;
}

MrfController make(MrfParams p = {}) { return MrfController::create(p).value(); }

TEST(MrfController, FeasibilityRuleKeepsOnlyCandidatesWithinVmax) {
  // v = (0.35, 0) = v_max, t_p = 0.15. Predicted speed |v + 0.15·u|: the zero input stays at
  // 0.35 (allowed); directions with sin θ > 0 or the ±y directions exceed it; the two directions
  // with sin θ = −0.866 give 0.1225 − 0.0909u + 0.0225u² ≤ 0.1225 for u ≤ 4.04 → allowed.
  // 1 + 2 directions × 5 magnitudes = 11.
  const auto sut = make();
  const auto out = sut.step(at(2, Vec3::Zero(), Vec3(0.35, 0, 0)), {}, std::nullopt, 0.05);
  EXPECT_EQ(out.candidate_count, 31);
  EXPECT_EQ(out.feasible_count, 11);
  EXPECT_FALSE(out.braking);
}

TEST(MrfController, BrakesWithTheSlowestCandidateWhenNoneIsFeasible) {
  // v = (1, 0) > v_max: every prediction is faster than 0.35. The slowest is u_max along
  // (−0.866, ∓0.5): v' = (0.90907, ∓0.0525). u* = α·u = 0.8·0.7·(−0.866, ∓0.5).
  const auto sut = make();
  const auto out = sut.step(at(2, Vec3::Zero(), Vec3(1.0, 0, 0)), {}, std::nullopt, 0.05);
  EXPECT_TRUE(out.braking);
  EXPECT_EQ(out.feasible_count, 1);
  EXPECT_NEAR(out.input_mps2.x(), -0.8 * 0.7 * std::sqrt(3.0) / 2, 1e-9);
  EXPECT_NEAR(std::abs(out.input_mps2.y()), 0.8 * 0.7 * 0.5, 1e-9);
  EXPECT_LE(out.velocity_cmd_mps.norm(), 0.35 + 1e-12);  // the command itself is clamped
}

TEST(MrfController, ScreeningMovesAwayFromANeighbourPredictedToCollide) {
  // Neighbour 0.3 m away along +y, both at rest, t_p = 0.6: u_max toward it predicts
  // 0.3 − 0.126 = 0.174 m < 2·r_coll = 0.24 m (refused); moving away lowers Ψ_a toward its
  // minimum at d_t = 0.5165 m. With the paper's printed "+ΣQΨ_a" the choice would be toward it.
  MrfParams p;
  p.horizon_s = 0.6;
  const auto sut = make(p);
  const std::vector<VehicleState> nb{at(3, Vec3(0, 0.3, 0))};
  const auto out = sut.step(at(2, Vec3::Zero()), nb, std::nullopt, 0.05);
  EXPECT_LT(out.input_mps2.y(), -1e-6);
}

TEST(MrfController, ScreeningMovesTowardADistantNeighbour) {
  // The same at 1.5 m: beyond d_t the attraction slope is dΨ_a/dd ≈ 1.93 /m, so Δu toward it
  // (0.025 m closer over 0.6 s) gains ≈ 0.049 against an input cost of e^(0.02) − 1 ≈ 0.020.
  // The velocity cost toward a missing leader (v_l = 0) is flattened (k_v = 100 m/s) so that
  // only the pair term and the input cost compete; the input must point toward it (+y).
  MrfParams p;
  p.horizon_s = 0.6;
  p.velocity_scale_mps = 100.0;
  const auto sut = make(p);
  const std::vector<VehicleState> nb{at(3, Vec3(0, 1.5, 0))};
  const auto out = sut.step(at(2, Vec3::Zero()), nb, std::nullopt, 0.05);
  EXPECT_GT(out.input_mps2.y(), 1e-6);
}

TEST(MrfController, NeverChoosesAPredictedCollisionWithTheLeader) {
  // Leader 0.25 m ahead along +y, both at rest. Any input with a +y component of 0.7 over 0.6 s
  // closes to < 0.24 m; the chosen one must keep the predicted gap ≥ 2·r_coll.
  MrfParams p;
  p.horizon_s = 0.6;
  const auto sut = make(p);
  VehicleState leader = at(1, Vec3(0, 0.25, 0));
  leader.role = Role::kLeader;
  const auto out = sut.step(at(2, Vec3::Zero()), {}, leader, 0.05);
  const auto& u = sut.candidates()[static_cast<std::size_t>(out.chosen_index)];
  const Vec3 predicted = 0.5 * 0.36 * u;
  EXPECT_GE((predicted - leader.position_m).norm(), 0.24);
}

TEST(MrfController, ConvergesBeforeTheCapAndStopsAtTheCap) {
  const std::vector<VehicleState> nb{at(3, Vec3(0.6, 0.1, 0), Vec3(0.2, 0, 0)),
                                     at(4, Vec3(-0.3, 0.7, 0), Vec3(0.19, 0.03, 0))};
  const VehicleState self = at(2, Vec3::Zero(), Vec3(0.18, 0.02, 0));
  MrfParams p;
  p.horizon_s = 0.6;
  const auto converged = make(p).step(self, nb, std::nullopt, 0.05);
  EXPECT_TRUE(converged.converged);
  EXPECT_LT(converged.iterations, p.max_iterations);
  p.max_iterations = 2;
  p.convergence_epsilon = 1e-14;
  const auto capped = make(p).step(self, nb, std::nullopt, 0.05);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.iterations, 2);
}

TEST(MrfController, SmoothsTheChosenInputWithThePreviousOne) {
  // Alone, at rest, no leader: every non-zero input costs more, so u = 0 is chosen.
  // u* = (1 − α)·u_last + α·0 = 0.2·(0.5, 0) = (0.1, 0); v* = 0 + 0.1·0.05 = (0.005, 0).
  const auto sut = make();
  const auto out = sut.step(at(2, Vec3::Zero(), Vec3::Zero(), Vec3(0.5, 0, 0)), {}, std::nullopt, 0.05);
  EXPECT_EQ(out.chosen_index, 0);
  EXPECT_NEAR(out.input_mps2.x(), 0.1, 1e-12);
  EXPECT_NEAR(out.velocity_cmd_mps.x(), 0.005, 1e-12);
}

TEST(MrfController, CommandLeadReplacesDtInTheVelocityCommand) {
  // As above, u* = (0.1, 0); with command_lead_s = 0.35: v* = 0 + 0.1·0.35 = (0.035, 0).
  MrfParams p;
  p.command_lead_s = 0.35;
  const auto out = make(p).step(at(2, Vec3::Zero(), Vec3::Zero(), Vec3(0.5, 0, 0)), {}, std::nullopt, 0.02);
  EXPECT_NEAR(out.velocity_cmd_mps.x(), 0.035, 1e-12);
}

TEST(MrfController, ClampsInputToUmaxAndCommandToVmax) {
  // u_last = (10, 0) → u* = 0.2·10 = 2 m/s² → clamped to 0.7. v = (0.35, 0) → v* = 0.385 →
  // clamped to 0.35.
  const auto sut = make();
  const auto out = sut.step(at(2, Vec3::Zero(), Vec3(0.35, 0, 0), Vec3(10, 0, 0)), {}, std::nullopt, 0.05);
  EXPECT_NEAR(out.input_mps2.norm(), 0.7, 1e-12);
  EXPECT_NEAR(out.velocity_cmd_mps.norm(), 0.35, 1e-12);
}

TEST(MrfController, NonFiniteStateGivesAnInvalidHoverOutput) {
  const auto sut = make();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto out = sut.step(at(2, Vec3(nan, 0, 0)), {}, std::nullopt, 0.05);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.velocity_cmd_mps, Vec3::Zero());
  // A non-finite neighbour is ignored, not propagated.
  const std::vector<VehicleState> nb{at(3, Vec3(nan, 0, 0))};
  const auto ok = sut.step(at(2, Vec3::Zero()), nb, std::nullopt, 0.05);
  EXPECT_TRUE(ok.valid);
  EXPECT_TRUE(ok.velocity_cmd_mps.allFinite());
}

TEST(MrfController, ANeighbourAlreadyInsideTheCollisionGapGivesFiniteBeliefsAndAnEscape) {
  // Neighbour at rest 0.14 m away along (0.62, −0.78), inside 2·r_coll = 0.24 m, t_p = 0.5: every
  // label of self against most of the neighbour's costs the penalty 1e4, so the allowed minimum
  // energy is in the thousands while the zero-padded labels (refused) stay near the unary terms:
  // exp(e_min − E) of a pad once overflowed and 0·inf made every belief NaN. Now Q is finite,
  // sums to 1, and the chosen input points away from the neighbour.
  MrfParams p;
  p.horizon_s = 0.5;
  const auto sut = make(p);
  const Vec3 offset(0.087, -0.109, 0);
  const std::vector<VehicleState> nb{at(3, offset)};
  const auto out = sut.step(at(2, Vec3::Zero()), nb, std::nullopt, 0.05);
  ASSERT_EQ(sut.belief_count(), 2);
  for (int node = 0; node < 2; ++node) {
    EXPECT_TRUE(sut.belief(node).allFinite()) << "node " << node;
    EXPECT_NEAR(sut.belief(node).sum(), 1.0, 1e-9) << "node " << node;
  }
  EXPECT_TRUE(std::isfinite(out.chosen_energy));
  EXPECT_LT(out.input_mps2.dot(offset), 0.0);
}

TEST(MrfController, MirrorTiesGoToTheLowerIndex) {
  // Leader far ahead on the +x axis flying +x; self at rest at the origin. The problem is
  // symmetric about the x axis, so direction j = 1 (θ = π/3, +y side) and j = 2 (θ = 2π/3, −y
  // side) of one magnitude tie; the lower index, j = 1, must win: index ≡ 1 (mod 6), u_y > 0.
  MrfParams p;
  p.horizon_s = 0.6;
  const auto sut = make(p);
  VehicleState leader = at(1, Vec3(5, 0, 0), Vec3(0.3, 0, 0));
  leader.role = Role::kLeader;
  const auto out = sut.step(at(2, Vec3::Zero()), {}, leader, 0.05);
  ASSERT_GT(out.chosen_index, 0);
  EXPECT_EQ((out.chosen_index - 1) % 6, 0);
  EXPECT_GT(out.input_mps2.y(), 0.0);
  EXPECT_GT(out.input_mps2.x(), 0.0);
}

TEST(MrfController, AloneAtRestKeepsStill) {
  // No neighbour, no leader, no previous input: every non-zero input only adds cost.
  const auto sut = make();
  const auto out = sut.step(at(2, Vec3::Zero()), {}, std::nullopt, 0.05);
  EXPECT_EQ(out.chosen_index, 0);
  EXPECT_EQ(out.velocity_cmd_mps, Vec3::Zero());
}

// chosen_energy is the chosen label's mean-field energy: Ψ_acc + Ψ_vel (v_l the leader's current
// velocity) + the leader pair against its own prediction (Q = 1) + Σ over follower neighbours of
// Q_b(y)·(Ψ_a or penalty + Ψ_align). The sums below use potentials.hpp's scalar functions on the
// Euler predictions p' = p + v·t_p + u·t_p²/2, v' = v + u·t_p; the pair tables are single
// precision and the angles a polynomial acos (2e-8 rad), hence the tolerances.
struct Predicted {
  Vec3 position_m, velocity_mps;
};
Predicted predicted(const VehicleState& s, const Vec3& u, double tp) {
  return {s.position_m + s.velocity_mps * tp + 0.5 * tp * tp * u, s.velocity_mps + tp * u};
}

double unary_by_hand(const MrfParams& p, const VehicleState& s, const Vec3& u, const VehicleState& leader) {
  const Predicted me = predicted(s, u, p.horizon_s);
  const Predicted ld = predicted(leader, leader.last_input_mps2, p.horizon_s);
  return input_cost(p, u, s.last_input_mps2) + velocity_cost(p, me.velocity_mps, leader.velocity_mps) +
         separation_energy(p, (me.position_m - ld.position_m).norm()) +
         alignment(p, me.velocity_mps, ld.velocity_mps);
}

VehicleState moving_leader() {
  VehicleState leader = at(1, Vec3(0.9, 0.5, 0), Vec3(0.2, 0.03, 0), Vec3(0.02, 0.05, 0));
  leader.role = Role::kLeader;
  return leader;
}

TEST(MrfChosenEnergy, AFollowerWithOnlyTheLeaderSumsItsFourPotentials) {
  MrfParams p;
  p.horizon_s = 0.5;
  const auto sut = make(p);
  const VehicleState self = at(2, Vec3::Zero(), Vec3(0.1, 0.05, 0), Vec3(0.05, -0.02, 0));
  const VehicleState leader = moving_leader();
  const auto out = sut.step(self, {}, leader, p.period_s);
  ASSERT_TRUE(out.valid);
  ASSERT_GE(out.chosen_index, 0);
  const Vec3 u = sut.candidates()[out.chosen_index];
  EXPECT_GT(u.norm(), 0.0);  // a turn toward the leader: every term of Ψ_acc is at work
  EXPECT_NEAR(out.chosen_energy, unary_by_hand(p, self, u, leader), 1e-6);
}

TEST(MrfChosenEnergy, AFollowerNeighbourAddsItsBeliefWeightedPairEnergies) {
  MrfParams p;
  p.horizon_s = 0.5;
  const auto sut = make(p);
  const VehicleState self = at(2, Vec3::Zero(), Vec3(0.1, 0.05, 0), Vec3(0.05, -0.02, 0));
  const std::vector<VehicleState> nb{at(3, Vec3(-0.3, 0.45, 0), Vec3(0.15, -0.02, 0), Vec3(-0.03, 0.04, 0))};
  const VehicleState leader = moving_leader();
  const auto out = sut.step(self, nb, leader, p.period_s);
  ASSERT_TRUE(out.valid);
  ASSERT_EQ(sut.belief_count(), 2);
  const Eigen::ArrayXd q_nb = sut.belief(1);
  ASSERT_EQ(q_nb.size(), static_cast<Eigen::Index>(sut.candidates().size()));
  EXPECT_NEAR(q_nb.sum(), 1.0, 1e-9);
  EXPECT_NEAR(sut.belief(0).sum(), 1.0, 1e-9);
  const Vec3 u = sut.candidates()[out.chosen_index];
  const Predicted me = predicted(self, u, p.horizon_s);
  double expected = unary_by_hand(p, self, u, leader);
  for (std::size_t y = 0; y < sut.candidates().size(); ++y) {
    const Predicted other = predicted(nb[0], sut.candidates()[y], p.horizon_s);
    expected += q_nb(static_cast<Eigen::Index>(y)) *
                (separation_energy(p, (me.position_m - other.position_m).norm()) +
                 alignment(p, me.velocity_mps, other.velocity_mps));
  }
  EXPECT_NEAR(out.chosen_energy, expected, 1e-4);
  // The neighbour's belief is its own mean-field update: Q_b ∝ exp(−E_b), zero where refused.
  EXPECT_GT(q_nb.maxCoeff(), 1.0 / static_cast<double>(q_nb.size()));
}

TEST(MrfController, AStepAfterALargerCliqueEqualsAFreshControllersStep) {
  // The workspace is reused between steps: nothing of a 5-neighbour step may leak into the next.
  MrfParams p;
  p.horizon_s = 0.5;
  auto reused = make(p);
  const auto fresh = make(p);
  const VehicleState self = at(2, Vec3::Zero(), Vec3(0.1, 0.05, 0), Vec3(0.05, -0.02, 0));
  std::vector<VehicleState> many;
  for (int i = 0; i < 5; ++i) many.push_back(at(3 + i, Vec3(0.5 * std::cos(i), 0.5 * std::sin(i), 0), Vec3(0.2, 0, 0)));
  const VehicleState leader = moving_leader();
  (void)reused.step(self, many, leader, p.period_s);
  const std::vector<VehicleState> one{many[1]};
  const auto a = reused.step(self, one, std::nullopt, p.period_s);
  const auto b = fresh.step(self, one, std::nullopt, p.period_s);
  EXPECT_EQ(a.chosen_index, b.chosen_index);
  EXPECT_EQ(a.chosen_energy, b.chosen_energy);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.velocity_cmd_mps, b.velocity_cmd_mps);
}

// The dead band of the paper's costs (docs/experiment-preset.md, "How the experiment preset keeps
// d_t", item 2). Ψ_acc and Ψ_vel grow like cones at u = 0: the smallest input Δu costs
// (e^(Δu/k_c) − 1) + (e^(Δu·t_p/k_v) − 1) beside a hovering leader (v = v_l = 0, u_last = 0),
// while it moves the prediction only s = Δu·t_p²/2. A lone follower therefore moves only where
// |dΨ_a/dd| exceeds about that cost / s. Experiment table (k_a 1.5, k_r 0.27, k_c 7, k_v 1):
//   t_p = 0.3 s: cost 0.020201 + 0.042894 = 0.063095, s = 0.0063 m → threshold ≈ 10.0 /m;
//   t_p = 1.0 s: cost 0.020201 + 0.150274 = 0.170475, s = 0.07 m   → threshold ≈ 2.44 /m;
//   k_v = 8 at t_p = 1.0 s: 0.020201 + 0.017654 = 0.037855           → threshold ≈ 0.54 /m.
// dΨ_a/dd = (a/k_a)e^(−d/k_a) − (b/k_r)e^(−d/k_r): +1.961 /m at 1.2 m (near its largest pull),
// −1.99 /m at 0.5 m, −11.79 /m at 0.22 m. The leader sits on +y, the axis of one candidate
// direction, so the radial candidates are the best ones and decide.
MrfParams dead_band_params(double horizon_s, double velocity_scale_mps = 1.0) {
  MrfParams p = paper_experiment_params();
  p.horizon_s = horizon_s;
  p.velocity_scale_mps = velocity_scale_mps;
  return p;
}

ControlOutput beside_hovering_leader(const MrfParams& p, double distance_m) {
  VehicleState leader = at(1, Vec3(0, distance_m, 0));
  leader.role = Role::kLeader;
  return make(p).step(at(2, Vec3::Zero()), {}, leader, p.period_s);
}

TEST(MrfDeadBand, ALoneFollowerHoldsStillBesideAHoveringLeaderAtEveryUsualDistance) {
  // t_p = 0.3 s (the experiment preset): threshold ≈ 10 /m, far above any attraction (≤ 1.97 /m)
  // and above the repulsion down to ≈ 0.25 m: at 0.5, 0.6381 (d_t), 0.8, 1.2 and 2.5 m it holds.
  const auto p = dead_band_params(0.3);
  for (double d : {0.5, 0.6381, 0.8, 1.2, 2.5}) {
    const auto out = beside_hovering_leader(p, d);
    EXPECT_EQ(out.chosen_index, 0) << "leader at " << d << " m";
    EXPECT_EQ(out.velocity_cmd_mps, Vec3::Zero()) << "leader at " << d << " m";
  }
}

TEST(MrfDeadBand, OnlyARepulsionAboveTheThresholdMovesIt) {
  // 0.22 m: |dΨ_a/dd| = 11.79 /m > 10.0 /m, so it backs away (−y).
  const auto out = beside_hovering_leader(dead_band_params(0.3), 0.22);
  EXPECT_LT(out.input_mps2.y(), -1e-6);
}

TEST(MrfDeadBand, ALongerHorizonStillDoesNotPullItInButAWeakerVelocityConeDoes) {
  // t_p = 1.0 s: threshold 2.44 /m > 1.961 /m at 1.2 m → it holds. With k_v = 8 the threshold
  // falls to 0.54 /m < 1.961 /m → it moves toward the leader (+y).
  EXPECT_EQ(beside_hovering_leader(dead_band_params(1.0), 1.2).chosen_index, 0);
  const auto out = beside_hovering_leader(dead_band_params(1.0, 8.0), 1.2);
  EXPECT_GT(out.input_mps2.y(), 1e-6);
}

// The experiment preset's answer to the band (config/presets/experiment.conf): t_p = 0.6 s and
// both pair gains ×20 (a 160, b 200; d_t depends on b/a only, so it stays 0.6381 m).
//   t_p = 0.6 s: cost 0.020201 + 0.087629 = 0.107830, s = 0.0252 m → threshold ≈ 4.279 /m.
//   Ψ_a''(d_t) = 10.585 /m² for the printed gains, so the band's half-width is
//   4.279 / 10.585 ≈ 40 cm with them and 4.279 / (20 · 10.585) ≈ 2.0 cm with ×20.
// dΨ_a/dd for the printed gains: +0.475 /m at d_t + 5 cm, +0.104 /m at d_t + 1 cm, −0.591 /m at
// d_t − 5 cm; ×20: +9.50, +2.07, −11.82 /m.
MrfParams stronger_pair_params(double gain_factor) {
  MrfParams p = dead_band_params(0.6);
  p.attraction_gain *= gain_factor;
  p.repulsion_gain *= gain_factor;
  return p;
}

TEST(MrfDeadBand, ScalingBothPairGainsKeepsTheDesiredDistance) {
  // d_t = ln((b/k_r)/(a/k_a)) / (1/k_r − 1/k_a) = 0.63810 m for (8, 10) and for (160, 200).
  EXPECT_NEAR(stronger_pair_params(1.0).desired_distance_m(), 0.63810, 1e-4);
  EXPECT_NEAR(stronger_pair_params(20.0).desired_distance_m(), 0.63810, 1e-4);
}

TEST(MrfDeadBand, WithThePrintedGainsFiveCentimetresOffIsStillInsideTheBand) {
  // 0.475 and 0.591 /m < 4.279 /m: it holds on both sides of d_t.
  const auto p = stronger_pair_params(1.0);
  EXPECT_EQ(beside_hovering_leader(p, 0.6381 + 0.05).chosen_index, 0);
  EXPECT_EQ(beside_hovering_leader(p, 0.6381 - 0.05).chosen_index, 0);
}

TEST(MrfDeadBand, TwentyTimesThePairGainsCorrectFiveCentimetresButNotOne) {
  const auto p = stronger_pair_params(20.0);
  // d_t + 5 cm: 9.50 /m > 4.279 /m → it closes in (+y).
  EXPECT_GT(beside_hovering_leader(p, 0.6381 + 0.05).input_mps2.y(), 1e-6);
  // d_t − 5 cm: 11.82 /m → it backs off (−y).
  EXPECT_LT(beside_hovering_leader(p, 0.6381 - 0.05).input_mps2.y(), -1e-6);
  // d_t + 1 cm: 2.07 /m < 4.279 /m → inside the ±2 cm band, it holds.
  const auto near = beside_hovering_leader(p, 0.6381 + 0.01);
  EXPECT_EQ(near.chosen_index, 0);
  EXPECT_EQ(near.velocity_cmd_mps, Vec3::Zero());
}

TEST(MrfParams, ValidationNamesTheField) {
  MrfParams p;
  p.repulsion_range_m = 2.0;  // a·k_r = 16 > b·k_a = 15: Ψ_a has no minimum
  auto r = MrfController::create(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "repulsion_range_m");
  p = {};
  p.smoothing = 1.5;
  r = MrfController::create(p);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "smoothing");
  EXPECT_NE(r.error().message.find("1.5"), std::string::npos);
  p = {};
  p.dimension = 4;
  EXPECT_EQ(MrfController::create(p).error().field, "dimension");
}

}  // namespace
}  // namespace flock::core
