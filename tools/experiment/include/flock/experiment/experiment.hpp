#pragma once
// Headless, in-process flight experiments: core controller + sim vehicle model, no DDS.
// The same core::Controller and core::select_neighbours calls the agents make, so a result here
// is what the swarm would do with perfect, instant communication.

#include "flock/common/config.hpp"
#include "flock/common/run_recorder.hpp"
#include "flock/core/controller.hpp"

#include <expected>
#include <memory>
#include <string>
#include <vector>

namespace flock::experiment {

struct RunOptions {
  std::string controller = "mrf";  ///< mrf | vasarhelyi
  unsigned seed = 1;
  bool measure_step_time = true;   ///< off: summary has step_time_us_median = null (byte-stable)
  int record_every = 1;            ///< record one step in this many (the metrics use recorded steps)
};

std::expected<std::unique_ptr<core::Controller>, std::string> make_controller(const config::Preset& preset,
                                                                               const std::string& name);

/// Seeded start positions: leader (id 1) at the path start, followers uniformly in a square of
/// init_box_m around it with at least init_min_spacing_m between any two vehicles.
std::expected<std::vector<core::Vec3>, std::string> start_positions(const config::Preset& preset, unsigned seed);

/// Runs one flight; the recorder holds every recorded step.
std::expected<common::RunRecorder, std::string> run(const config::Preset& preset, const RunOptions& options);

}  // namespace flock::experiment
