#pragma once
// Multi-seed comparison of controllers: comparison.json (means over seeds of every summary key)
// and comparison.md (a table set beside the paper's claims, algorithm.md §10).

#include "flock/common/run_recorder.hpp"

#include <map>
#include <string>
#include <vector>

namespace flock::experiment {

struct ControllerRuns {
  std::string controller;
  std::vector<common::RunSummary> runs;  ///< one per seed, in seed order
};

std::string comparison_json(const std::string& preset, const std::string& scenario,
                            const std::vector<ControllerRuns>& all);
std::string comparison_markdown(const std::string& preset, const std::string& scenario,
                                const std::vector<ControllerRuns>& all);

}  // namespace flock::experiment
