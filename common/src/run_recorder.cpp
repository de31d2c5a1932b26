#include "flock/common/run_recorder.hpp"

#include "flock/common/data_dir.hpp"
#include "flock/common/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace flock::common {
namespace {

constexpr double kFormationOrder = 0.95;
constexpr double kFormationDistanceFactor = 1.5;
constexpr double kFormationHold_s = 5.0;

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double hi = *mid;
  return 0.5 * (hi + *std::max_element(v.begin(), mid));
}

std::string python_for_plots() {
  if (const char* env = std::getenv("FLOCK_PYTHON"); env && *env) return env;
  if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

std::string script_dir() { return common::data_path("scripts", "FLOCK_SCRIPT_DIR"); }

/// Runs argv (argv[0] looked up in PATH when it has no '/') with stdout and stderr to `log_path`,
/// no shell in between, and waits for it.
std::expected<void, std::string> run_plot_script(const std::vector<std::string>& argv, const std::string& log_path) {
  // (<fcntl.h> declares `struct flock`, which clashes with namespace flock: the log is opened here.)
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> log(std::fopen(log_path.c_str(), "w"), &std::fclose);
  if (!log) return std::unexpected("cannot write '" + log_path + "': " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fileno(log.get()), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fileno(log.get()), STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = argv[0].find('/') == std::string::npos
                     ? posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ)
                     : posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return std::unexpected("cannot start '" + argv[0] + "': " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return std::unexpected(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  if (WIFEXITED(status)) return std::unexpected(argv[1] + " exited " + std::to_string(WEXITSTATUS(status)));
  return std::unexpected(argv[1] + " was killed by signal " + std::to_string(WTERMSIG(status)));
}

constexpr double kFlushPeriod_s = 1.0;
constexpr const char* kCsvHeader =
    "t_s,id,role,mode,px_m,py_m,pz_m,vx_mps,vy_mps,vz_mps,ux_mps2,uy_mps2,uz_mps2,"
    "order,d_min_m,d_avg_m,d_max_m,unsafe,neighbours\n";

std::string csv_rows(double t_s, const std::vector<RecordedVehicle>& frame, const core::InstantMetrics& m) {
  std::string out;
  char buf[512];
  for (const auto& v : frame) {
    const auto& st = v.state;
    std::snprintf(buf, sizeof buf,
                  "%.4f,%d,%s,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,", t_s,
                  st.id, st.role == core::Role::kLeader ? "leader" : "follower", v.mode.c_str(), st.position_m.x(),
                  st.position_m.y(), st.position_m.z(), st.velocity_mps.x(), st.velocity_mps.y(),
                  st.velocity_mps.z(), st.last_input_mps2.x(), st.last_input_mps2.y(), st.last_input_mps2.z(),
                  m.order, m.d_min_m, m.d_avg_m, m.d_max_m, m.unsafe ? 1 : 0);
    out += buf;
    for (std::size_t k = 0; k < v.neighbour_ids.size(); ++k) {
      if (k > 0) out += '|';
      out += std::to_string(v.neighbour_ids[k]);
    }
    out += '\n';
  }
  return out;
}

bool put(std::FILE* f, const std::string& text) {
  return std::fwrite(text.data(), 1, text.size(), f) == text.size();
}

}  // namespace

std::expected<void, std::string> write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) return std::unexpected("cannot write '" + tmp + "': " + std::strerror(errno));
  const bool ok = put(f, text) && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int saved = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    return std::unexpected("write error on '" + tmp + "': " + std::strerror(ok ? errno : saved));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return std::unexpected("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(errno));
  }
  return {};
}

std::expected<void, std::string> RunRecorder::stream_to(const std::string& dir) {
  namespace fs = std::filesystem;
  // The rows streamed so far are no longer held, so they cannot be replayed into a second file.
  if (frames_dropped_) return std::unexpected("timeseries.csv is already streamed to '" + stream_dir_ + "'");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return std::unexpected("cannot create run folder '" + dir + "': " + ec.message());
  const std::string path = (fs::path(dir) / "timeseries.csv").string();
  stream_.reset(std::fopen(path.c_str(), "w"));
  if (!stream_) return std::unexpected("cannot write '" + path + "': " + std::strerror(errno));
  stream_dir_ = dir;
  stream_error_.clear();
  bool ok = put(stream_.get(), kCsvHeader);
  for (std::size_t i = 0; i < frames_.size() && ok; ++i) ok = put(stream_.get(), csv_rows(times_s_[i], frames_[i], metrics_[i]));
  frames_dropped_ = frames_dropped_ || !frames_.empty();
  frames_.clear();
  frames_.shrink_to_fit();
  next_flush_t_s_ = (times_s_.empty() ? 0.0 : times_s_.back()) + kFlushPeriod_s;
  if (!ok || !flush()) return std::unexpected("write error on '" + path + "': " + std::strerror(errno));
  return {};
}

bool RunRecorder::flush() {
  if (!stream_) return stream_error_.empty();
  if (stream_error_.empty() && (std::fflush(stream_.get()) != 0 || std::ferror(stream_.get()))) {
    stream_error_ = "write error on '" + stream_dir_ + "/timeseries.csv': " + std::strerror(errno);
  }
  return stream_error_.empty();
}

RunRecorder::RunRecorder(RunInfo info) : info_(std::move(info)) {}

void RunRecorder::record(double t_s, const std::vector<RecordedVehicle>& vehicles) {
  std::vector<RecordedVehicle> frame = vehicles;
  std::sort(frame.begin(), frame.end(), [](const auto& a, const auto& b) { return a.state.id < b.state.id; });
  std::vector<core::VehicleState> states;
  std::vector<std::vector<int>> neighbours;
  states.reserve(frame.size());
  for (const auto& v : frame) {
    states.push_back(v.state);
    neighbours.push_back(v.neighbour_ids);
  }
  metrics_.push_back(core::compute_instant_metrics(states, neighbours, info_.collision_radius_m));
  times_s_.push_back(t_s);
  // Effort over every follower sample; path length per follower.
  vehicles_max_ = std::max(vehicles_max_, static_cast<int>(frame.size()));
  for (const auto& v : frame) {
    if (v.state.role == core::Role::kLeader) continue;
    const double u = v.state.last_input_mps2.norm();
    ++effort_count_;
    const double delta = u - effort_mean_;
    effort_mean_ += delta / static_cast<double>(effort_count_);
    effort_m2_ += delta * (u - effort_mean_);
    auto it = last_position_m_.find(v.state.id);
    if (it != last_position_m_.end()) path_m_[v.state.id] += (v.state.position_m - it->second).norm();
    else path_m_[v.state.id] = 0.0;
    last_position_m_[v.state.id] = v.state.position_m;
  }
  if (stream_ && stream_error_.empty()) {
    if (!put(stream_.get(), csv_rows(t_s, frame, metrics_.back()))) {
      stream_error_ = "write error on '" + stream_dir_ + "/timeseries.csv': " + std::strerror(errno);
    } else if (t_s >= next_flush_t_s_) {
      next_flush_t_s_ = t_s + kFlushPeriod_s;
      (void)flush();
    }
  }
  if (stream_) frames_dropped_ = true;  // its rows are in the stream (or its error)
  else frames_.push_back(std::move(frame));
}

RunSummary RunRecorder::summarize() const {
  RunSummary s;
  s.info = info_;
  const std::size_t n = times_s_.size();
  if (n == 0) return s;
  s.duration_s = times_s_.back() - times_s_.front() + info_.dt_s;
  s.vehicles = vehicles_max_;

  const double d_t = info_.desired_distance_m;
  std::optional<std::size_t> formed_at;
  std::optional<std::size_t> run_start;
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = metrics_[i].order >= kFormationOrder && metrics_[i].d_max_m <= kFormationDistanceFactor * d_t;
    if (!ok) {
      run_start.reset();
      continue;
    }
    if (!run_start) run_start = i;
    if (times_s_[i] - times_s_[*run_start] + 1e-9 >= kFormationHold_s) {
      formed_at = run_start;
      break;
    }
  }
  const std::size_t w0 = formed_at.value_or(0);
  if (formed_at) s.formation_time_s = times_s_[*formed_at];
  double order_sum = 0, d_avg_sum = 0, d_max_sum = 0, err_sum = 0;
  s.order_min = 1.0;
  for (std::size_t i = w0; i < n; ++i) {
    order_sum += metrics_[i].order;
    s.order_min = std::min(s.order_min, metrics_[i].order);
    d_avg_sum += metrics_[i].d_avg_m;
    d_max_sum += metrics_[i].d_max_m;
    err_sum += std::abs(metrics_[i].d_avg_m - d_t);
  }
  const double w = static_cast<double>(n - w0);
  s.order_mean = order_sum / w;
  s.d_avg_mean_m = d_avg_sum / w;
  s.d_max_mean_m = d_max_sum / w;
  s.distance_error_m = err_sum / w;

  s.d_min_m = std::numeric_limits<double>::infinity();
  for (const auto& m : metrics_) {
    s.d_min_m = std::min(s.d_min_m, m.d_min_m);
    if (m.unsafe) ++s.unsafe_steps;
  }

  if (effort_count_ > 0) {
    s.effort_mean_mps2 = effort_mean_;
    s.effort_std_mps2 = std::sqrt(effort_m2_ / static_cast<double>(effort_count_));
  }
  if (!path_m_.empty()) {
    double total = 0;
    for (const auto& [id, len] : path_m_) total += len;
    s.path_length_mean_m = total / static_cast<double>(path_m_.size());
  }
  s.step_time_us_median = median(step_times_us_);
  return s;
}

std::string summary_to_json(const RunSummary& s) {
  Json j = Json::object();
  j["controller"] = s.info.controller;
  j["preset"] = s.info.preset;
  j["scenario"] = s.info.scenario;
  j["seed"] = s.info.seed;
  j["vehicles"] = s.vehicles;
  j["duration_s"] = json_number(s.duration_s);
  j["dt_s"] = json_number(s.info.dt_s);
  j["desired_distance_m"] = json_number(s.info.desired_distance_m);
  j["formation_time_s"] = s.formation_time_s ? json_number(*s.formation_time_s) : Json(nullptr);
  j["order_mean"] = json_number(s.order_mean);
  j["order_min"] = json_number(s.order_min);
  j["d_avg_mean_m"] = json_number(s.d_avg_mean_m);
  j["d_max_mean_m"] = json_number(s.d_max_mean_m);
  j["distance_error_m"] = json_number(s.distance_error_m);
  j["d_min_m"] = json_number(s.d_min_m);
  j["unsafe_steps"] = s.unsafe_steps;
  j["effort_mean_mps2"] = json_number(s.effort_mean_mps2);
  j["effort_std_mps2"] = json_number(s.effort_std_mps2);
  j["path_length_mean_m"] = json_number(s.path_length_mean_m);
  j["step_time_us_median"] = json_number(s.step_time_us_median);
  for (const auto& [k, v] : s.extras) j[k] = json_number(v);
  j["interrupted"] = s.interrupted;
  return json_text(j);
}

std::expected<RunSummary, std::string> RunRecorder::write(const std::string& dir, bool plot,
                                                          const std::map<std::string, double>& extras,
                                                          bool interrupted) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return std::unexpected("cannot create run folder '" + dir + "': " + ec.message());
  const bool streamed_here = stream_ && fs::equivalent(fs::path(stream_dir_), fs::path(dir), ec);
  if (streamed_here) {
    const bool ok = flush();
    const int closed = std::fclose(stream_.release());
    if (!ok) return std::unexpected(stream_error_);
    if (closed != 0) return std::unexpected("write error on '" + dir + "/timeseries.csv': " + std::strerror(errno));
  } else if (frames_dropped_) {
    return std::unexpected("timeseries.csv was streamed to '" + stream_dir_ + "', not '" + dir + "'");
  } else {
    std::string csv = kCsvHeader;
    for (std::size_t i = 0; i < frames_.size(); ++i) csv += csv_rows(times_s_[i], frames_[i], metrics_[i]);
    if (auto w = write_file_atomically((fs::path(dir) / "timeseries.csv").string(), csv); !w) return std::unexpected(w.error());
  }
  RunSummary s = summarize();
  s.extras = extras;
  s.interrupted = interrupted;
  if (step_times_us_.empty()) s.step_time_us_median = RunSummary::kNotMeasured;
  if (auto w = write_file_atomically((fs::path(dir) / "summary.json").string(), summary_to_json(s)); !w) {
    return std::unexpected(w.error());
  }
  if (plot) {
    const std::string log = (fs::path(dir) / "plot.log").string();
    if (auto p = run_plot_script({python_for_plots(), script_dir() + "/plot_run.py", dir, "--dt-target",
                                  num(info_.desired_distance_m)},
                                 log);
        !p) {
      return std::unexpected("plotting failed: " + p.error() + " (see " + log + "); CSV and summary were written");
    }
  }
  return s;
}

}  // namespace flock::common
