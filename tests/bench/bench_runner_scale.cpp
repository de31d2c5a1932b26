// The batch runner's speed against real time at 7, 100, 1 000 and 10 000 vehicles (issue 14,
// item 5): MRF at the paper's simulation parameters (preset paper-tuned), 7 vehicles on the
// paper's scenario (paper-sim), the larger swarms on large-swarm (a start box grown with N, the
// leader on a long S-curve). Each size runs `--repetitions` times per thread count; the JSON
// holds every wall time and the median real-time factor (simulated seconds per wall second,
// flock::experiment::run from start placement to the last step, every step recorded in memory,
// no step timing, no files), with the process's CPU seconds and the load average, which tell a
// run that had the cores from one that shared them. Numbers, not pass/fail: nothing here is a test.
//
//   build/bin/bench_runner_scale --out tests/bench/results/runner_scale.json
#include "flock/common/config.hpp"
#include "flock/common/json.hpp"
#include "flock/experiment/experiment.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>

namespace {

struct Size {
  int vehicles;
  const char* scenario;
  double simulated_s;  ///< long enough for a few seconds of wall time
  double target_factor;
};

constexpr Size kSizes[] = {{7, "paper-sim", 30.0, 200.0},
                           {100, "large-swarm", 10.0, 20.0},
                           {1000, "large-swarm", 5.0, 5.0},
                           {10000, "large-swarm", 5.0, 1.0}};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double l = -1.0;
  in >> l;
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Batch-runner real-time factor at 7, 100, 1000 and 10000 vehicles; writes JSON."};
  std::string out_path = "tests/bench/results/runner_scale.json";
  int repetitions = 3;
  std::vector<int> thread_counts{1, static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))};
  int max_vehicles = 10000;
  app.add_option("--out", out_path, "JSON file to write")->capture_default_str();
  app.add_option("--repetitions", repetitions, "Runs per size and thread count")->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--threads", thread_counts, "Thread counts to measure")->check(CLI::Range(1, 256));
  app.add_option("--max-vehicles", max_vehicles, "Skip the sizes above this")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  thread_counts.erase(std::unique(thread_counts.begin(), thread_counts.end()), thread_counts.end());

  flock::common::Json results = flock::common::Json::array();
  for (const Size& size : kSizes) {
    if (size.vehicles > max_vehicles) continue;
    auto preset = flock::config::load_preset("paper-tuned", size.scenario);
    if (!preset) {
      std::cerr << "bench_runner_scale: " << preset.error().message << "\n";
      return 2;
    }
    preset->scenario.vehicles = size.vehicles;
    preset->scenario.duration_s = size.simulated_s;
    for (int threads : thread_counts) {
      flock::common::Json walls = flock::common::Json::array(), cpus = flock::common::Json::array();
      std::vector<double> wall_s;
      const double load_before = load_average_1min();
      for (int r = 0; r < repetitions; ++r) {
        flock::experiment::RunOptions opt;
        opt.measure_step_time = false;
        opt.threads = threads;
        const double cpu0 = cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        auto rec = flock::experiment::run(*preset, opt);
        const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cpus.push_back(flock::common::json_number(cpu_seconds() - cpu0, 4));
        if (!rec) {
          std::cerr << "bench_runner_scale: " << rec.error() << "\n";
          return 1;
        }
        wall_s.push_back(w);
        walls.push_back(flock::common::json_number(w, 4));
      }
      const double factor = size.simulated_s / median(wall_s);
      std::cerr << size.vehicles << " vehicles, " << threads << " thread(s): " << factor << "x real time (target "
                << size.target_factor << "x)\n";
      flock::common::Json row = flock::common::Json::object();
      row["vehicles"] = size.vehicles;
      row["scenario"] = size.scenario;
      row["threads"] = threads;
      row["simulated_s"] = flock::common::json_number(size.simulated_s, 3);
      row["steps"] = std::lround(size.simulated_s / preset->mrf.period_s);
      row["wall_s"] = walls;
      row["cpu_s"] = cpus;  // user + system of this process: below threads × wall when starved
      row["real_time_factor_median"] = flock::common::json_number(factor, 3);
      row["target_real_time_factor"] = flock::common::json_number(size.target_factor, 1);
      row["met"] = factor >= size.target_factor;
      row["load_average_1min_before"] = flock::common::json_number(load_before, 2);
      row["load_average_1min_after"] = flock::common::json_number(load_average_1min(), 2);
      results.push_back(row);
    }
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  flock::common::Json doc = flock::common::Json::object();
  doc["benchmark"] = "runner_scale";
  doc["preset"] = "paper-tuned";
  doc["controller"] = "mrf";
  doc["hardware_threads"] = std::thread::hardware_concurrency();
  doc["repetitions"] = repetitions;
  doc["max_rss_mb"] = flock::common::json_number(static_cast<double>(usage.ru_maxrss) / 1024.0, 1);
  doc["results"] = results;
  std::ofstream out(out_path);
  out << flock::common::json_text(doc) << "\n";
  if (!out) {
    std::cerr << "bench_runner_scale: cannot write " << out_path << "\n";
    return 1;
  }
  return 0;
}
