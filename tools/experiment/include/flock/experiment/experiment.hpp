#pragma once
// Headless, in-process flight experiments: core controller + sim vehicle model, no DDS.
// Every vehicle flies the same core::Guidance the agents and the leader fly (built by
// common/flight_setup.hpp), so a result here is what the swarm would do with instant
// communication, and, with mocap_noise_m, with the motion capture's noise and velocity filter.
// A step costs O(N): each follower is handed only the states a core::UniformGrid finds among its
// k + 1 nearest (plus the leader), which give the same selection as every state; the vehicles are
// stepped on `threads` threads, with the same result for any number (docs/flock-experiment.md).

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
  /// Motion capture: 0 flies on the true states; > 0 sees every vehicle through noisy position
  /// fixes (this 1-sigma white noise per axis) at mocap_rate_hz and core::VelocityEstimator, as
  /// flock-mocap-bridge does (seeded by `seed`).
  double mocap_noise_m = 0.0;
  double mocap_rate_hz = 120.0;
  /// Threads for the vehicles' steps and physics (0: std::thread::hardware_concurrency()). The
  /// result is the same for any number.
  int threads = 0;
  /// true: each follower is handed the states a grid finds for it (O(N) per step); false: every
  /// state (O(N²)), the reference the grid must reproduce exactly (tests compare the two).
  bool neighbour_grid = true;
  /// Non-empty: timeseries.csv is written into this folder as the run goes and no frame is held
  /// in memory (RunRecorder::stream_to; write() the recorder to the same folder). Empty: the
  /// recorder holds every recorded frame, vehicles × steps of them.
  std::string stream_dir;
};

/// Runs one flight; the recorder holds every recorded step (or has streamed it to stream_dir).
std::expected<common::RunRecorder, std::string> run(const config::Preset& preset, const RunOptions& options);

}  // namespace flock::experiment
