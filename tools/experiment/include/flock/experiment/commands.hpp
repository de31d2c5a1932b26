#pragma once
// The flock-experiment subcommands. Each returns a process exit code: 0 ok, 1 run failure,
// 2 bad input (unknown preset, bad config, unreadable file), with the message on stderr.

#include <string>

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
};

int run_command(const CommonArgs& args, const std::string& controller, unsigned seed);
int compare_command(const CommonArgs& args, int seeds, unsigned first_seed, const std::string& controllers);

}  // namespace flock::experiment
