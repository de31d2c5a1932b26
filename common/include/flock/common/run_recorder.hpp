#pragma once
// Records a flight (simulated in-process, or observed over DDS by a monitor) and writes the run
// folder: timeseries.csv, summary.json and, on request, the paper-style plots (scripts/plot_run.py,
// matplotlib from Debian's python3-matplotlib). The same writer serves flock-experiment and
// flock-swarm, so both produce the same files with the same keys.
//
// With stream_to(dir), timeseries.csv is written as the run goes: every record() appends its rows
// and the file is flushed at least once per second of t_s (and on flush()), so a killed process
// leaves every second up to its end on disk. A streaming recorder keeps no frame once its rows are
// written (the summary's effort and path length are accumulated as frames come), so its memory
// does not grow with vehicles × steps, only with steps (one InstantMetrics each). summary.json is written atomically (a temporary file,
// fsync, rename) and says whether the run was interrupted. Every write is checked.
//
// timeseries.csv has one row per (step, vehicle): t_s, id, role, mode, px, py, pz, vx, vy, vz,
// ux, uy, uz, and the step's metrics (order, d_min_m, d_avg_m, d_max_m, unsafe) repeated on
// each row of the step, plus the neighbour ids joined by '|'.

#include "flock/core/metrics.hpp"
#include "flock/core/types.hpp"

#include <cstdio>
#include <expected>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flock::common {

struct RecordedVehicle {
  core::VehicleState state;  ///< last_input_mps2 holds the input applied this step
  std::string mode = "FLOCKING";
  std::vector<int> neighbour_ids;
};

struct RunInfo {
  std::string controller;
  std::string preset;
  std::string scenario;
  unsigned seed = 0;
  double dt_s = 0.05;
  double desired_distance_m = 0.0;
  double collision_radius_m = 0.12;
};

/// Summary keys of issue "Flocking core" plus optional extras (DDS runs add deadline_misses, …).
struct RunSummary {
  RunInfo info;
  int vehicles = 0;
  double duration_s = 0.0;
  std::optional<double> formation_time_s;
  // A figure that was not measured (no frame recorded, no step timed) stays NaN: null in JSON.
  static constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();
  double order_mean = kNotMeasured, order_min = kNotMeasured, d_avg_mean_m = kNotMeasured,
         d_max_mean_m = kNotMeasured, distance_error_m = kNotMeasured;
  double d_min_m = kNotMeasured;
  long unsafe_steps = 0;
  double effort_mean_mps2 = kNotMeasured, effort_std_mps2 = kNotMeasured, path_length_mean_m = kNotMeasured;
  double step_time_us_median = kNotMeasured;
  std::map<std::string, double> extras;  ///< written as extra numeric keys
  bool interrupted = false;              ///< stopped (signal) before its planned end
};

class RunRecorder {
 public:
  explicit RunRecorder(RunInfo info);
  /// Creates `dir` and starts timeseries.csv there (the rows recorded so far, then every new one).
  std::expected<void, std::string> stream_to(const std::string& dir);
  /// Pushes the streamed rows to the file; false once a write failed.
  bool flush();
  /// One sample instant. Vehicles may come in any order; the leader has role kLeader.
  void record(double t_s, const std::vector<RecordedVehicle>& vehicles);
  void add_step_time_us(double us) { step_times_us_.push_back(us); }
  RunSummary summarize() const;
  /// Creates `dir`, completes (or writes) timeseries.csv, writes summary.json atomically; with
  /// `plot`, then runs the plot script.
  std::expected<RunSummary, std::string> write(const std::string& dir, bool plot,
                                               const std::map<std::string, double>& extras = {},
                                               bool interrupted = false);
  std::size_t steps() const { return times_s_.size(); }
  const core::InstantMetrics& last_metrics() const { return metrics_.back(); }

 private:
  RunInfo info_;
  std::vector<double> times_s_;
  std::vector<std::vector<RecordedVehicle>> frames_;  ///< only while not streaming
  bool frames_dropped_ = false;                       ///< some frame went to the stream only
  std::vector<core::InstantMetrics> metrics_;
  // The summary's per-sample figures, accumulated in record order (Welford for the effort).
  int vehicles_max_ = 0;
  double effort_mean_ = 0.0, effort_m2_ = 0.0;
  long effort_count_ = 0;
  std::map<int, double> path_m_;
  std::map<int, core::Vec3> last_position_m_;
  std::vector<double> step_times_us_;
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> stream_;
  std::string stream_dir_;
  std::string stream_error_;
  double next_flush_t_s_ = 0.0;
};

/// Writes `path` through `path.tmp`, fsync and rename: readers see the old file or the whole new one.
std::expected<void, std::string> write_file_atomically(const std::string& path, const std::string& text);

/// Serialises a summary as JSON with a fixed key order and fixed precision (byte-stable).
std::string summary_to_json(const RunSummary& s);

}  // namespace flock::common
