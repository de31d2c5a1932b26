#pragma once
// The flock-experiment subcommands. Each returns a process exit code: 0 ok, 1 run failure,
// 2 bad input (unknown preset, bad config, unreadable file), with the message on stderr.

#include "flock/common/config.hpp"

#include <expected>
#include <string>
#include <vector>

namespace flock::experiment {

struct CommonArgs {
  std::string scenario = "paper-sim";
  std::string preset = "paper-tuned";
  std::string out_dir;
  int vehicles = 0;         ///< 0: the scenario's
  double duration_s = 0.0;  ///< 0: the scenario's
  bool plot = false;
  bool timing = true;
  int record_every = 1;
  double mocap_noise_m = 0.0;   ///< RunOptions::mocap_noise_m
  double mocap_rate_hz = 120.0; ///< RunOptions::mocap_rate_hz
  int threads = 0;              ///< RunOptions::threads (0: the hardware's)
  std::vector<std::string> sets;  ///< --set section.key=value overrides
};

/// The preset and scenario of `args`, with its --set overrides and then `extra` on top.
std::expected<config::Preset, std::string> load_with_overrides(const CommonArgs& args,
                                                               const config::ConfigTable& extra);

int run_command(const CommonArgs& args, const std::string& controller, unsigned seed);
/// Random search over the controller's documented search space (see tune.cpp); every controller
/// gets the same budget, seeds and objective. Writes DIR/tune.json and DIR/best.conf.
int tune_command(const CommonArgs& args, const std::string& controller, int budget, int seeds, unsigned first_seed);
int compare_command(const CommonArgs& args, int seeds, unsigned first_seed, const std::string& controllers);

}  // namespace flock::experiment
