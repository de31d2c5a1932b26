#include "flock/experiment/commands.hpp"

#include "flock/common/flight_setup.hpp"
#include "flock/experiment/experiment.hpp"
#include "flock/experiment/report.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace flock::experiment {
namespace {

}  // namespace

std::expected<config::Preset, std::string> load_with_overrides(const CommonArgs& a,
                                                               const config::ConfigTable& extra) {
  config::ConfigTable overrides;
  for (const auto& s : a.sets)
    if (auto ok = config::add_override(overrides, s); !ok) return std::unexpected(ok.error().message);
  for (const auto& [k, v] : extra) overrides[k] = v;
  auto p = config::load_preset(a.preset, a.scenario, overrides);
  if (!p) return std::unexpected(p.error().message);
  if (a.vehicles > 0) p->scenario.vehicles = a.vehicles;
  if (a.duration_s > 0) p->scenario.duration_s = a.duration_s;
  return *p;
}

namespace {

std::expected<config::Preset, std::string> load(const CommonArgs& a) { return load_with_overrides(a, {}); }

bool write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

}  // namespace

int run_command(const CommonArgs& args, const std::string& controller, unsigned seed) {
  auto preset = load(args);
  if (!preset) {
    std::cerr << "flock-experiment: " << preset.error() << "\n";
    return 2;
  }
  RunOptions opt{controller, seed, args.timing, args.record_every, args.mocap_noise_m, args.mocap_rate_hz, args.threads};
  opt.stream_dir = args.out_dir;
  const auto t0 = std::chrono::steady_clock::now();
  auto rec = run(*preset, opt);
  if (!rec) {
    std::cerr << "flock-experiment: " << rec.error() << "\n";
    return 2;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto summary = rec->write(args.out_dir, args.plot);
  if (!summary) {
    std::cerr << "flock-experiment: " << summary.error() << "\n";
    return 1;
  }
  std::cerr << "flock-experiment: " << controller << " " << preset->name << " seed " << seed << ": "
            << preset->scenario.duration_s << " s simulated in " << wall_s << " s ("
            << preset->scenario.duration_s / wall_s << "x real time), order " << summary->order_mean
            << ", d_min " << summary->d_min_m << " m, formed "
            << (summary->formation_time_s ? "at " + std::to_string(*summary->formation_time_s) + " s" : "never")
            << "; wrote " << args.out_dir << "\n";
  return 0;
}

int compare_command(const CommonArgs& args, int seeds, unsigned first_seed, const std::string& controllers) {
  auto preset = load(args);
  if (!preset) {
    std::cerr << "flock-experiment: " << preset.error() << "\n";
    return 2;
  }
  std::vector<std::string> names;
  std::stringstream ss(controllers);
  for (std::string n; std::getline(ss, n, ',');)
    if (!n.empty()) names.push_back(n);
  for (const auto& n : names) {
    if (auto c = config::make_controller(*preset, n); !c) {
      std::cerr << "flock-experiment: " << c.error() << "\n";
      return 2;
    }
  }
  std::vector<ControllerRuns> all;
  const int total = seeds * static_cast<int>(names.size());
  int done = 0;
  const auto t_start = std::chrono::steady_clock::now();
  for (const auto& n : names) {
    ControllerRuns cr{n, {}};
    for (int s = 0; s < seeds; ++s) {
      const unsigned seed = first_seed + static_cast<unsigned>(s);
      const std::string dir = (std::filesystem::path(args.out_dir) / (n + "-seed" + std::to_string(seed))).string();
      RunOptions opt{n, seed, args.timing, args.record_every, args.mocap_noise_m, args.mocap_rate_hz, args.threads};
      opt.stream_dir = dir;
      auto rec = run(*preset, opt);
      if (!rec) {
        std::cerr << "flock-experiment: " << rec.error() << "\n";
        return 2;
      }
      auto sum = rec->write(dir, args.plot && s == 0);
      if (!sum) {
        std::cerr << "flock-experiment: " << sum.error() << "\n";
        return 1;
      }
      cr.runs.push_back(*sum);
      ++done;
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      std::cerr << "[" << done << "/" << total << "] " << n << " seed " << seed << ": order "
                << sum->order_mean << ", d_min " << sum->d_min_m << " m, unsafe " << sum->unsafe_steps
                << ", effort " << sum->effort_mean_mps2 << " m/s^2, formed "
                << (sum->formation_time_s ? std::to_string(*sum->formation_time_s) + " s" : "never") << "  ("
                << el << " s elapsed)\n";
    }
    all.push_back(std::move(cr));
  }
  const std::filesystem::path out(args.out_dir);
  if (!write_file(out / "comparison.json", comparison_json(preset->name, preset->scenario.name, all)) ||
      !write_file(out / "comparison.md", comparison_markdown(preset->name, preset->scenario.name, all))) {
    std::cerr << "flock-experiment: cannot write the comparison into " << args.out_dir << "\n";
    return 1;
  }
  std::cout << comparison_markdown(preset->name, preset->scenario.name, all);
  return 0;
}

}  // namespace flock::experiment
