#include "flock/experiment/commands.hpp"
#include "flock/experiment/experiment.hpp"

#include "flock/common/json.hpp"
#include "flock/common/run_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

namespace flock::experiment {
namespace {

/// One searched parameter: a config key and its range (sampled uniformly, or log-uniformly).
struct Dim {
  const char* key;
  double lo, hi;
  bool log;
};

/// The search spaces. MRF: only the scoring horizon (algorithm.md §7: the literal t_p stalls);
/// every other MRF value stays the paper's. Vásárhelyi: its published parameters have no values
/// for this problem's scale (d_t ≈ 0.5 m, 0.2–0.35 m/s), so each is searched over a range
/// around that scale.
std::vector<Dim> space_of(const std::string& controller) {
  if (controller == "mrf") return {{"mrf.horizon_s", 0.15, 1.0, false}};
  if (controller == "olfati-saber")
    return {{"olfati.range_ratio", 1.1, 2.5, false},          {"olfati.sigma_epsilon", 0.02, 0.5, true},
            {"olfati.bump_h", 0.05, 0.5, false},              {"olfati.phi_a", 0.5, 5.0, true},
            {"olfati.gradient_gain", 0.1, 3.0, true},         {"olfati.consensus_gain", 0.1, 3.0, true},
            {"olfati.leader_position_gain", 0.01, 0.5, true}, {"olfati.leader_velocity_gain", 0.1, 2.0, true}};
  return {{"vasarhelyi.flock_speed_mps", 0.1, 0.3, false},  {"vasarhelyi.repulsion_range_m", 0.3, 0.8, false},
          {"vasarhelyi.repulsion_gain_per_s", 0.2, 3.0, true}, {"vasarhelyi.friction_range_m", 0.2, 1.0, false},
          {"vasarhelyi.friction_gain", 0.05, 1.0, true},      {"vasarhelyi.friction_slack_mps", 0.0, 0.1, false},
          {"vasarhelyi.friction_slope_per_s", 0.5, 5.0, true}, {"vasarhelyi.friction_accel_mps2", 0.1, 2.0, true},
          {"vasarhelyi.cohesion_range_m", 0.4, 1.0, false},   {"vasarhelyi.cohesion_gain_per_s", 0.05, 1.0, true}};
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

struct Trial {
  config::ConfigTable values;
  double score = 0;
  bool feasible = false;
  double order = 0, error_m = 0, d_min_m = 0, effort = 0, formation_s = 0;
  int formed = 0;
};

}  // namespace

int tune_command(const CommonArgs& args, const std::string& controller, int budget, int seeds, unsigned first_seed) {
  auto base = load_with_overrides(args, {});
  if (!base) {
    std::cerr << "flock-experiment: " << base.error() << "\n";
    return 2;
  }
  if (controller != "mrf" && controller != "vasarhelyi" && controller != "olfati-saber") {
    std::cerr << "flock-experiment: unknown controller '" << controller
              << "' (expected mrf, vasarhelyi or olfati-saber)\n";
    return 2;
  }
  const auto space = space_of(controller);
  std::mt19937 rng(20230606u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Trial> trials;
  for (int t = 0; t < budget; ++t) {
    Trial trial;
    if (t > 0) {  // trial 0 is the preset as it stands
      for (const auto& d : space) {
        const double x = unit(rng);
        const double v = d.log ? d.lo * std::pow(d.hi / d.lo, x) : d.lo + (d.hi - d.lo) * x;
        trial.values[d.key] = config::ConfigEntry{fmt(v), -1};
      }
    }
    auto preset = load_with_overrides(args, trial.values);
    if (!preset) {
      std::cerr << "flock-experiment: " << preset.error() << "\n";
      return 2;
    }
    double order = 0, err = 0, formation = 0;
    trial.d_min_m = std::numeric_limits<double>::infinity();
    long unsafe = 0;
    for (int s = 0; s < seeds; ++s) {
      auto rec = run(*preset, RunOptions{controller, first_seed + static_cast<unsigned>(s), false, 1, args.mocap_noise_m, args.mocap_rate_hz, args.threads});
      if (!rec) {
        std::cerr << "flock-experiment: " << rec.error() << "\n";
        return 2;
      }
      const auto sum = rec->summarize();
      order += sum.order_mean / seeds;
      err += sum.distance_error_m / seeds;
      trial.effort += sum.effort_mean_mps2 / seeds;
      formation += (sum.formation_time_s ? *sum.formation_time_s : sum.duration_s) / seeds;
      trial.formed += sum.formation_time_s ? 1 : 0;
      trial.d_min_m = std::min(trial.d_min_m, sum.d_min_m);
      unsafe += sum.unsafe_steps;
    }
    const double d_t = preset->mrf.desired_distance_m();
    trial.order = order;
    trial.error_m = err;
    trial.formation_s = formation;
    trial.feasible = trial.formed == seeds && unsafe == 0 && trial.d_min_m >= 0.24;
    // The objective, identical for every controller: order, distance keeping and formation speed,
    // subject to safety and to every seed forming. Control effort is deliberately not in it.
    trial.score = order - err / d_t - 0.5 * formation / preset->scenario.duration_s;
    if (!trial.feasible) trial.score -= 10.0 - static_cast<double>(trial.formed) / seeds;
    std::cerr << "[tune " << controller << " " << (t + 1) << "/" << budget << "] score " << fmt(trial.score)
              << (trial.feasible ? "" : " (infeasible)") << ": order " << fmt(order) << ", |d_avg-d_t| "
              << fmt(err) << " m, d_min " << fmt(trial.d_min_m) << " m, formed " << trial.formed << "/" << seeds
              << ", effort " << fmt(trial.effort) << "\n";
    trials.push_back(std::move(trial));
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i < trials.size(); ++i)
    if (trials[i].score > trials[best].score) best = i;

  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(args.out_dir, ec);
  using common::json_number;
  common::Json doc = common::Json::object();
  doc["controller"] = controller;
  doc["budget"] = budget;
  doc["seeds"] = seeds;
  doc["first_seed"] = first_seed;
  doc["best_trial"] = best;
  common::Json list = common::Json::array();
  for (const auto& t : trials) {
    common::Json params = common::Json::object();
    for (const auto& [k, v] : t.values) params[k] = json_number(std::strtod(v.value.c_str(), nullptr));
    list.push_back({{"score", json_number(t.score)},
                    {"feasible", t.feasible},
                    {"order_mean", json_number(t.order)},
                    {"distance_error_m", json_number(t.error_m)},
                    {"d_min_m", json_number(t.d_min_m)},
                    {"formed", t.formed},
                    {"effort_mean_mps2", json_number(t.effort)},
                    {"params", std::move(params)}});
  }
  doc["trials"] = std::move(list);
  if (auto w = common::write_file_atomically((fs::path(args.out_dir) / "tune.json").string(), common::json_text(doc));
      !w) {
    std::cerr << "flock-experiment: " << w.error() << "\n";
    return 1;
  }
  std::ofstream conf(fs::path(args.out_dir) / "best.conf");
  conf << "# best of " << budget << " trials for " << controller << " (score " << fmt(trials[best].score)
       << "); trial 0 is the preset unchanged\n";
  std::string section;
  for (const auto& [k, v] : trials[best].values) {
    const auto dot = k.find('.');
    if (k.substr(0, dot) != section) {
      section = k.substr(0, dot);
      conf << "[" << section << "]\n";
    }
    conf << k.substr(dot + 1) << " = " << v.value << "\n";
  }
  std::cout << "best trial " << best << " score " << fmt(trials[best].score) << "; wrote " << args.out_dir
            << "/tune.json and best.conf\n";
  return 0;
}

}  // namespace flock::experiment
