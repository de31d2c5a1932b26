// RunRecorder summaries on hand-made flights, and determinism of the in-process runner.
#include "flock/common/run_recorder.hpp"
#include "flock/common/flight_setup.hpp"
#include "flock/experiment/experiment.hpp"
#include "../scratch_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace flock {
namespace {

using core::Vec3;

common::RecordedVehicle veh(int id, Vec3 p, Vec3 v, Vec3 u, std::vector<int> nb, bool leader = false) {
  common::RecordedVehicle r;
  r.state.id = id;
  r.state.role = leader ? core::Role::kLeader : core::Role::kFollower;
  r.state.position_m = p;
  r.state.velocity_mps = v;
  r.state.last_input_mps2 = u;
  r.neighbour_ids = std::move(nb);
  return r;
}

TEST(RunRecorder, FormationEffortAndPathLengthByHand) {
  // Two vehicles 0.5 m apart (d_t 0.5): aligned from t = 2 s on, misaligned before.
  // dt = 1 s, 10 steps. Formation: order ≥ 0.95 and d_max ≤ 0.75 held for 5 s → first at t = 2.
  // Follower |u| = 0.3 every step → effort mean 0.3, std 0. Follower moves 0.1 m per step → 0.9 m.
  common::RunRecorder sut({"mrf", "p", "s", 1, 1.0, 0.5, 0.12});
  for (int k = 0; k < 10; ++k) {
    const Vec3 vf = k < 2 ? Vec3(0, 0.1, 0) : Vec3(0.1, 0, 0);
    sut.record(k, {veh(1, Vec3(0.1 * k, 0, 0), Vec3(0.1, 0, 0), Vec3::Zero(), {}, true),
                   veh(2, Vec3(0.1 * k, 0.5, 0), vf, Vec3(0.3, 0, 0), {1})});
  }
  const auto s = sut.summarize();
  ASSERT_TRUE(s.formation_time_s.has_value());
  EXPECT_DOUBLE_EQ(*s.formation_time_s, 2.0);
  EXPECT_DOUBLE_EQ(s.order_mean, 1.0);
  EXPECT_NEAR(s.d_avg_mean_m, 0.5, 1e-12);
  EXPECT_NEAR(s.distance_error_m, 0.0, 1e-12);
  EXPECT_NEAR(s.effort_mean_mps2, 0.3, 1e-12);
  EXPECT_NEAR(s.effort_std_mps2, 0.0, 1e-9);
  EXPECT_NEAR(s.path_length_mean_m, 0.9, 1e-12);
  EXPECT_EQ(s.unsafe_steps, 0);
  EXPECT_EQ(s.vehicles, 2);
}

TEST(RunRecorder, NeverFormedIsNullAndUnsafeStepsCount) {
  common::RunRecorder sut({"mrf", "p", "s", 1, 1.0, 0.5, 0.12});
  for (int k = 0; k < 4; ++k)
    sut.record(k, {veh(1, Vec3::Zero(), Vec3(0.1, 0, 0), Vec3::Zero(), {}, true),
                   veh(2, Vec3(0.2, 0, 0), Vec3(-0.1, 0, 0), Vec3::Zero(), {1})});
  const auto s = sut.summarize();
  EXPECT_FALSE(s.formation_time_s.has_value());
  EXPECT_EQ(s.unsafe_steps, 4);  // 0.2 m < 2·0.12 m
  EXPECT_NEAR(s.d_min_m, 0.2, 1e-12);
  EXPECT_NE(common::summary_to_json(s).find("\"formation_time_s\": null"), std::string::npos);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Experiment, SameSeedGivesTheSameSummaryByteForByte) {
  auto preset = config::load_preset("paper-tuned", "paper-sim").value();
  preset.scenario.duration_s = 20;
  const test::ScratchDir scratch("determinism");
  const auto& dir = scratch.path();
  auto write = [&](unsigned seed, const std::string& name) {
    auto rec = experiment::run(preset, {"mrf", seed, false, 1});
    EXPECT_TRUE(rec.has_value());
    EXPECT_TRUE(rec->write((dir / name).string(), false).has_value());
  };
  write(3, "a");
  write(3, "b");
  write(4, "c");
  EXPECT_EQ(slurp(dir / "a" / "summary.json"), slurp(dir / "b" / "summary.json"));
  EXPECT_EQ(slurp(dir / "a" / "timeseries.csv"), slurp(dir / "b" / "timeseries.csv"));
  EXPECT_NE(slurp(dir / "a" / "summary.json"), slurp(dir / "c" / "summary.json"));  // the seed matters
  EXPECT_NE(slurp(dir / "a" / "summary.json").find("\"step_time_us_median\": null"), std::string::npos);
}

TEST(Experiment, StartPositionsKeepTheMinimumSpacing) {
  auto preset = config::load_preset("paper-tuned", "paper-sim").value();
  const auto pos = config::start_positions(preset, 11).value();
  ASSERT_EQ(pos.size(), 7u);
  for (std::size_t i = 0; i < pos.size(); ++i)
    for (std::size_t j = i + 1; j < pos.size(); ++j)
      EXPECT_GE((pos[i] - pos[j]).norm(), preset.scenario.init_min_spacing_m);
  // A fixed box too small for them is an error; a growing one (the default) widens to fit.
  preset.scenario.init_box_m = 0.5;
  preset.scenario.init_box_fixed = true;
  EXPECT_FALSE(config::start_positions(preset, 11).has_value());
  preset.scenario.init_box_fixed = false;
  EXPECT_TRUE(config::start_positions(preset, 11).has_value());
}

TEST(Experiment, TheStartBoxGrowsWithTheSwarmOnly) {
  auto preset = config::load_preset("paper-tuned", "paper-flight").value();
  const double s_m = preset.scenario.init_min_spacing_m;  // 0.8 m in paper-flight
  // 7 vehicles: s·(1.5·√7 − 1) = 2.97·s, inside the paper's 3 m box, which stays.
  EXPECT_DOUBLE_EQ(config::start_box_m(preset.scenario), 3.0);
  // 100: s·(1.5·10 − 1) = 14·s; and every one of them placed at least s apart.
  preset.scenario.vehicles = 100;
  EXPECT_NEAR(config::start_box_m(preset.scenario), 14.0 * s_m, 1e-12);
  const auto pos = config::start_positions(preset, 3);
  ASSERT_TRUE(pos.has_value()) << pos.error();
  ASSERT_EQ(pos->size(), 100u);
  double closest_m = 1e9;
  for (std::size_t i = 0; i < pos->size(); ++i)
    for (std::size_t j = i + 1; j < pos->size(); ++j) closest_m = std::min(closest_m, ((*pos)[i] - (*pos)[j]).norm());
  EXPECT_GE(closest_m, s_m);
  // A scenario can pin its box: init_box_scaling = fixed.
  auto pinned = config::load_preset("paper-tuned", "paper-flight", {{"scenario.init_box_scaling", {"fixed", -1}}});
  ASSERT_TRUE(pinned.has_value()) << pinned.error().message;
  pinned->scenario.vehicles = 100;
  EXPECT_DOUBLE_EQ(config::start_box_m(pinned->scenario), 3.0);
}

}  // namespace
}  // namespace flock
