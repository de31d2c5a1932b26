// flock-experiment: headless, in-process flocking experiments (core + vehicle model, no DDS).
#include "flock/common/config.hpp"
#include "flock/experiment/commands.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  CLI::App app{"flock-experiment: reproduce the MRF flocking paper's simulation in-process, no DDS.\n"
               "Writes timeseries.csv, summary.json (and PNG plots with --plot) into --out."};
  app.require_subcommand(1);
  flock::experiment::CommonArgs args;
  std::string controller = "mrf", controllers = "mrf,vasarhelyi,olfati-saber";
  unsigned seed = 1;
  int seeds = 10;
  auto add_common = [&](CLI::App* sub) {
    sub->add_option("--scenario", args.scenario, "Scenario name (config/scenarios) or .conf path")->capture_default_str();
    sub->add_option("--preset", args.preset, "Preset name (config/presets) or .conf path")->capture_default_str();
    sub->add_option("--out", args.out_dir, "Output folder")->required();
    sub->add_option("--vehicles", args.vehicles, "Override the scenario's vehicle count (leader included)")
        ->check(CLI::Range(1, flock::config::kMaxVehicles));
    sub->add_option("--duration", args.duration_s, "Override the scenario's duration in seconds")
        ->check(CLI::PositiveNumber);
    sub->add_option("--record-every", args.record_every, "Record one control step in N")->check(CLI::Range(1, 1000));
    sub->add_flag("--plot", args.plot, "Also write PNG figures (needs python3-matplotlib)");
    sub->add_flag("!--no-timing", args.timing, "Do not time controller steps (summary byte-stable)");
    sub->add_option("--threads", args.threads,
                    "Threads that step the vehicles (default: the hardware's, " +
                        std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
                        " here); the result is the same for any number")
        ->check(CLI::Range(1, 256));
    sub->add_option("--set", args.sets, "Override a preset value: section.key=value (repeatable)");
    sub->add_option("--mocap-noise-m", args.mocap_noise_m,
                    "See every vehicle through motion capture: 1-sigma position noise per axis in metres, "
                    "filtered by flock-mocap-bridge's velocity estimator (0: the true states)")
        ->check(CLI::Range(0.0, 0.1))->capture_default_str();
    sub->add_option("--mocap-rate-hz", args.mocap_rate_hz, "Motion-capture frame rate with --mocap-noise-m")
        ->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  };
  auto* run = app.add_subcommand("run", "Fly one seeded run of one controller");
  add_common(run);
  run->add_option("--controller", controller, "mrf | vasarhelyi | olfati-saber")
      ->check(CLI::IsMember({"mrf", "vasarhelyi", "olfati-saber"}))->capture_default_str();
  run->add_option("--seed", seed, "Random seed for start positions and noise")->capture_default_str();
  auto* cmp = app.add_subcommand("compare", "Run every controller over the same seeds and compare");
  add_common(cmp);
  cmp->add_option("--seeds", seeds, "Number of seeds (1..N)")->check(CLI::Range(1, 1000))->capture_default_str();
  cmp->add_option("--first-seed", seed, "First seed")->capture_default_str();
  cmp->add_option("--controllers", controllers, "Comma-separated controllers")->capture_default_str();
  int budget = 24;
  auto* tune = app.add_subcommand("tune", "Random-search one controller's parameters (same budget/objective for all)");
  add_common(tune);
  tune->add_option("--controller", controller, "mrf | vasarhelyi | olfati-saber")
      ->check(CLI::IsMember({"mrf", "vasarhelyi", "olfati-saber"}))->capture_default_str();
  tune->add_option("--budget", budget, "Parameter sets to try (trial 0 = the preset)")->check(CLI::Range(1, 10000))
      ->capture_default_str();
  tune->add_option("--seeds", seeds, "Seeds per parameter set")->check(CLI::Range(1, 1000));
  tune->add_option("--first-seed", seed, "First tuning seed (keep them apart from evaluation seeds)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (run->parsed()) return flock::experiment::run_command(args, controller, seed);
  if (tune->parsed()) return flock::experiment::tune_command(args, controller, budget, seeds, seed);
  return flock::experiment::compare_command(args, seeds, seed, controllers);
}
