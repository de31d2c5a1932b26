// The MRF step's instruction-set variants (mrf_isa.hpp) fly the same steps: every level this
// build holds and this CPU runs is compared with "default" (the library's own flags) on random
// cliques, 2-D and 3-D, with and without a leader, some close enough to refuse candidates.
//
// Tolerances, from how the variants differ: the same operations in the same order, with wider
// vectors and FMA (Eigen's pmadd, and GCC contracting a multiply and an add), so each float
// operation may round differently by up to 1 ulp (2^-24 relative). A pair-table entry is one
// of: the collision penalty 1e4, reached as Ψ + 1·(1e4 − Ψ) (two roundings, ≤ 2 ulp(1e4) =
// 2e-3), or |Ψ| ≤ 15 after about 30 operations (sqrt, the acos polynomial, two exps; ≤ 30 ulp
// of 15 ≈ 3e-5). A label's energy adds, per neighbour, the Q-weighted sum (Q sums to 1) of
// these over 136 padded labels in float (≤ 136 ulp of the sum's magnitude ≤ 15 ≈ 1.2e-4).
// So |ΔE| ≤ 2.2e-3 per neighbour (tol_e); the double unary terms add only 1e-15 relative. A
// belief Q ∝ exp(−E) moves by at most Q·2·max|ΔE| per sweep, and a neighbour's moved beliefs
// move E by at most as much again (2 sweeps here): |ΔQ| ≤ 4·tol_e. The chosen label (argmax Q)
// can change only if ln(Q_best/Q_runner-up), an energy gap, is within 2·(tol_e + tol_e), so it
// is compared where that gap is wider; the command is then the same double arithmetic on the
// same label (1e-12).
#include "flock/core/mrf_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstdlib>
#include <random>
#include <string>

namespace flock::core {
namespace {

constexpr double kEnergyTolPerNeighbour = 2.2e-3;

struct Case {
  MrfParams params;
  VehicleState self;
  std::vector<VehicleState> neighbours;
  std::optional<VehicleState> leader;
};

Case random_case(std::mt19937& rng, int dimension) {
  std::uniform_real_distribution<double> pos(-1.2, 1.2), vel(-0.3, 0.3), acc(-0.5, 0.5);
  auto vehicle = [&](int id) {
    VehicleState s;
    s.id = id;
    s.position_m = Vec3(pos(rng), pos(rng), dimension == 3 ? 1.0 + 0.3 * pos(rng) : 1.0);
    s.velocity_mps = Vec3(vel(rng), vel(rng), dimension == 3 ? 0.3 * vel(rng) : 0.0);
    s.last_input_mps2 = Vec3(acc(rng), acc(rng), 0.0);
    return s;
  };
  Case c;
  c.params.horizon_s = 0.5;
  if (dimension == 3) {
    c.params.dimension = 3;
    c.params.direction_count = 8;
    c.params.elevation_count = 3;
  }
  c.self = vehicle(2);
  c.self.position_m.head<2>().setZero();
  const int n = std::uniform_int_distribution<int>(1, 4)(rng);
  for (int i = 0; i < n; ++i) c.neighbours.push_back(vehicle(3 + i));
  if (std::bernoulli_distribution(0.7)(rng)) {
    c.leader = vehicle(1);
    c.leader->role = Role::kLeader;
  }
  return c;
}

TEST(MrfIsa, TheDefaultLevelIsAlwaysThereAndCreateTakesTheBest) {
  const auto levels = MrfController::isa_levels();
  ASSERT_FALSE(levels.empty());
  EXPECT_EQ(levels.back(), "default");
  const auto sut = MrfController::create(MrfParams{}).value();
  if (std::getenv("FLOCK_MRF_ISA") == nullptr) {
    EXPECT_EQ(sut.isa(), levels.front());
  }
  for (const auto level : levels) EXPECT_EQ(MrfController::create(MrfParams{}, level).value().isa(), level);
  const auto copy = sut;
  EXPECT_EQ(copy.isa(), sut.isa());
}

TEST(MrfIsa, AnUnknownLevelIsRefusedByName) {
  const auto r = MrfController::create(MrfParams{}, "x86-64-v9");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().field, "isa");
  EXPECT_NE(r.error().message.find("x86-64-v9"), std::string::npos);
}

TEST(MrfIsa, EveryLevelFliesTheDefaultLevelsStepsWithinFloatRounding) {
  std::mt19937 rng(20261215);
  std::map<std::string, int> compared;
  for (int trial = 0; trial < 60; ++trial) {
    const Case c = random_case(rng, trial % 2 == 0 ? 2 : 3);
    const auto reference = MrfController::create(c.params, "default").value();
    const auto ref = reference.step(c.self, c.neighbours, c.leader, c.params.period_s);
    const double tol_e = kEnergyTolPerNeighbour * static_cast<double>(c.neighbours.size());
    const double tol_q = 4.0 * tol_e;
    for (const auto level : MrfController::isa_levels()) {
      SCOPED_TRACE(std::string(level) + ", trial " + std::to_string(trial));
      const auto sut = MrfController::create(c.params, level).value();
      const auto out = sut.step(c.self, c.neighbours, c.leader, c.params.period_s);
      EXPECT_EQ(out.feasible_count, ref.feasible_count);
      EXPECT_EQ(out.braking, ref.braking);
      ASSERT_EQ(sut.belief_count(), reference.belief_count());
      for (int node = 0; node < sut.belief_count(); ++node)
        EXPECT_LE((sut.belief(node) - reference.belief(node)).abs().maxCoeff(), tol_q) << "node " << node;
      Eigen::ArrayXd q = reference.belief(0);
      const double best = q.maxCoeff();
      q(ref.chosen_index) = -1.0;
      if (std::log(best / q.maxCoeff()) <= 4.0 * tol_e) continue;  // too close to call
      ++compared[std::string(level)];
      EXPECT_EQ(out.chosen_index, ref.chosen_index);
      EXPECT_NEAR(out.chosen_energy, ref.chosen_energy, tol_e);
      EXPECT_LE((out.velocity_cmd_mps - ref.velocity_cmd_mps).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((out.input_mps2 - ref.input_mps2).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  for (const auto level : MrfController::isa_levels())  // enough clear choices to mean something
    EXPECT_GE(compared[std::string(level)], 30) << level;
}

}  // namespace
}  // namespace flock::core
