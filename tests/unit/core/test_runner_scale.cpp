// The in-process runner at scale: the neighbour grid and the threads change how fast a run goes,
// never what it flies (timeseries and summary byte for byte), and 10 000 vehicles run.
#include "flock/common/flight_setup.hpp"
#include "flock/experiment/experiment.hpp"
#include "../scratch_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace flock {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `preset` with `opt` (untimed) into dir/name; returns timeseries.csv + summary.json.
std::string fly(const config::Preset& preset, experiment::RunOptions opt, const std::filesystem::path& dir,
                const std::string& name) {
  opt.measure_step_time = false;
  opt.stream_dir = (dir / name).string();
  auto rec = experiment::run(preset, opt);
  EXPECT_TRUE(rec.has_value()) << (rec ? "" : rec.error());
  if (!rec) return {};
  EXPECT_TRUE(rec->write(opt.stream_dir, false).has_value());
  return slurp(dir / name / "timeseries.csv") + slurp(dir / name / "summary.json");
}

void expect_grid_and_threads_change_nothing(int vehicles, double duration_s, double mocap_noise_m) {
  auto preset = config::load_preset("paper-tuned", "paper-sim").value();
  preset.scenario.vehicles = vehicles;
  preset.scenario.duration_s = duration_s;
  const test::ScratchDir scratch("grid");
  experiment::RunOptions opt;
  opt.seed = 3;
  opt.mocap_noise_m = mocap_noise_m;
  opt.threads = 1;
  opt.neighbour_grid = false;
  const std::string every_state = fly(preset, opt, scratch.path(), "all");
  opt.neighbour_grid = true;
  const std::string grid_1 = fly(preset, opt, scratch.path(), "grid1");
  opt.threads = 2;
  const std::string grid_2 = fly(preset, opt, scratch.path(), "grid2");
  ASSERT_GT(every_state.size(), 1000u);
  EXPECT_TRUE(every_state == grid_1) << vehicles << " vehicles: the grid changed the flight";
  EXPECT_TRUE(grid_1 == grid_2) << vehicles << " vehicles: two threads changed the flight";
}

TEST(ExperimentScale, SevenVehiclesFlyTheSameWithAndWithoutTheGrid) {
  expect_grid_and_threads_change_nothing(7, 30.0, 0.0);
}

TEST(ExperimentScale, FiftyVehiclesFlyTheSameWithAndWithoutTheGridOnOneOrTwoThreads) {
  expect_grid_and_threads_change_nothing(50, 6.0, 0.0);
  expect_grid_and_threads_change_nothing(50, 3.0, 0.002);  // motion capture's noise and filter
}

TEST(ExperimentScale, FiniteSensingRadiusFliesTheSameWithTheGrid) {
  auto preset = config::load_preset("paper-tuned", "paper-sim").value();
  preset.scenario.vehicles = 40;
  preset.scenario.duration_s = 5.0;
  preset.mrf.sensing_radius_m = 1.3;  // fewer than k neighbours for some vehicles at the start
  const test::ScratchDir scratch("radius");
  experiment::RunOptions opt;
  opt.neighbour_grid = false;
  const std::string every_state = fly(preset, opt, scratch.path(), "all");
  opt.neighbour_grid = true;
  EXPECT_TRUE(every_state == fly(preset, opt, scratch.path(), "grid"));
}

TEST(ExperimentScale, TenThousandVehiclesRunAFewStepsWithFiniteMetrics) {
  auto preset = config::load_preset("paper-tuned", "large-swarm").value();
  preset.scenario.vehicles = 10000;
  preset.scenario.duration_s = 3 * preset.mrf.period_s;
  auto rec = experiment::run(preset, {});
  ASSERT_TRUE(rec.has_value()) << rec.error();
  ASSERT_EQ(rec->steps(), 3u);
  const auto m = rec->last_metrics();
  EXPECT_TRUE(std::isfinite(m.order) && std::isfinite(m.d_min_m) && std::isfinite(m.d_avg_m) &&
              std::isfinite(m.d_max_m));
  EXPECT_GE(m.d_min_m, 0.9 * preset.scenario.init_min_spacing_m);  // 3 steps: barely moved
  EXPECT_FALSE(m.unsafe);
  EXPECT_EQ(rec->summarize().vehicles, 10000);
}

}  // namespace
}  // namespace flock
