// One controller step for the paper's 2-D case (k = 3 + leader, 31 candidates) and a 3-D case
// with 131 candidates; plus the in-process runner's speed against real time.
#include "mrf_cliques.hpp"

#include "flock/core/mrf_controller.hpp"
#include "flock/core/vasarhelyi.hpp"
#include "flock/experiment/experiment.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

namespace {

void run_mrf(benchmark::State& state, flock::core::MrfParams params) {
  auto sut = flock::core::MrfController::create(params).value();
  const auto c = flock::bench::make_clique(params.dimension);
  double iterations = 0;
  for (auto _ : state) {
    auto out = sut.step(c.self, c.neighbours, c.leader, params.period_s);
    iterations += out.iterations;
    benchmark::DoNotOptimize(out);
  }
  state.counters["candidates"] = static_cast<double>(sut.candidates().size());
  state.counters["iterations"] = iterations / static_cast<double>(state.iterations());
  state.SetLabel(std::string(sut.isa()));  // the step's instruction-set level (FLOCK_MRF_ISA)
}

void BM_MrfStep2D(benchmark::State& state) { run_mrf(state, flock::bench::params_2d()); }
BENCHMARK(BM_MrfStep2D)->Unit(benchmark::kMicrosecond);

void BM_MrfStep3D(benchmark::State& state) { run_mrf(state, flock::bench::params_3d()); }
BENCHMARK(BM_MrfStep3D)->Unit(benchmark::kMicrosecond);

void BM_VasarhelyiStep(benchmark::State& state) {
  auto sut = flock::core::VasarhelyiController::create({}).value();
  const auto c = flock::bench::make_clique(2);
  for (auto _ : state) benchmark::DoNotOptimize(sut.step(c.self, c.neighbours, c.leader, 0.05));
}
BENCHMARK(BM_VasarhelyiStep)->Unit(benchmark::kMicrosecond);

/// Whole in-process runs: the counter real_time_factor is simulated seconds per wall second.
void BM_ExperimentRealTimeFactor(benchmark::State& state) {
  auto preset = flock::config::load_preset("paper-tuned", "paper-sim").value();
  preset.scenario.vehicles = static_cast<int>(state.range(0));
  preset.scenario.duration_s = state.range(0) > 20 ? 5.0 : 30.0;
  preset.scenario.init_box_m = state.range(0) > 20 ? 14.0 : preset.scenario.init_box_m;
  double factor_sum = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto rec = flock::experiment::run(preset, {"mrf", 1, false, 1, 0.0, 120.0, 1});  // one thread: pinned to one core
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(rec);
    factor_sum += preset.scenario.duration_s / wall;
  }
  state.counters["real_time_factor"] = factor_sum / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ExperimentRealTimeFactor)->Arg(7)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
