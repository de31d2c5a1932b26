#include "flock/swarm/swarm_app.hpp"

#include "flock/common/app/clock.hpp"
#include "flock/common/app/logging.hpp"
#include "flock/common/app/status_file.hpp"
#include "flock/common/data_dir.hpp"
#include "flock/common/json.hpp"
#include "flock/common/number_parse.hpp"
#include "flock/swarm/monitor.hpp"
#include "flock/swarm/supervisor.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace flock::swarm {
namespace {

std::string vehicle_name(int id) { return id == 1 ? "leader" : "agent-" + std::to_string(id); }
/// The participant name the vehicle's process announces (vehicle_main.cpp).
std::string participant_name(int id) { return id == 1 ? "flock-leader" : "flock-agent-" + std::to_string(id); }

/// The vehicles whose status file (written about once a second) does not yet list every other
/// vehicle's participant as a DDS peer it can talk to (authorised; without security, discovered),
/// each with those ids. Spatial partitions do not matter here: every participant discovers every
/// other. A missing or unreadable file counts as no peer.
std::vector<std::pair<int, std::vector<int>>> not_connected(const std::string& status_dir, int vehicles) {
  std::vector<std::pair<int, std::vector<int>>> out;
  for (int id = 1; id <= vehicles; ++id) {
    std::set<std::string> peers;
    std::ifstream in(status_dir + vehicle_name(id) + ".json");
    const common::Json doc = common::Json::parse(in, nullptr, false);
    if (!doc.is_discarded() && doc.contains("dds_peers") && doc["dds_peers"].is_array())
      for (const auto& p : doc["dds_peers"])
        if (p.value("state", "") == "authorised" || p.value("state", "") == "discovered") peers.insert(p.value("name", ""));
    std::vector<int> unseen;
    for (int other = 1; other <= vehicles; ++other)
      if (other != id && !peers.contains(participant_name(other))) unseen.push_back(other);
    if (!unseen.empty()) out.emplace_back(id, std::move(unseen));
  }
  return out;
}

std::vector<std::string> common_args(const dds::CommonOptions& c) {
  std::vector<std::string> a{"--domain", std::to_string(c.domain_id), "--swarm", c.swarm, "--dds-profile",
                             c.profile, "--log-level", c.log_level, "--preset", c.preset};
  if (!c.scenario.empty()) {
    a.push_back("--scenario");
    a.push_back(c.scenario);
  }
  if (!c.profiles_file.empty()) {
    a.push_back("--dds-profiles-file");
    a.push_back(c.profiles_file);
  }
  for (const auto& set : c.sets) a.insert(a.end(), {"--set", set});
  if (c.ros2_names) a.push_back("--ros2-names");
  if (c.require_security) a.push_back("--require-security");
  if (c.drop_data_percent > 0) a.insert(a.end(), {"--dds-drop-data-percent", std::to_string(c.drop_data_percent)});
  if (c.state_delay_s > 0) a.insert(a.end(), {"--dds-state-delay-s", fmt::format("{}", c.state_delay_s)});
  a.insert(a.end(), {"--handshake-stall-s", fmt::format("{}", c.handshake_stall_s)});
  return a;
}

/// --secure: a keystore in a fresh temporary folder, made by scripts/keystore.sh (its output in
/// LOGDIR/keystore-*.log), with the enclaves "monitor" (operator), "sim", "leader" and "agent-N";
/// the folder and its private keys are deleted with this object.
class ThrowawayKeystore {
 public:
  /// keep_dir not empty: the keystore goes there (it must not exist yet) and is kept.
  static std::expected<std::unique_ptr<ThrowawayKeystore>, std::string> create(int vehicles, const std::string& keep_dir,
                                                                               const std::string& log_dir,
                                                                               const std::shared_ptr<spdlog::logger>& log) {
    std::string dir = keep_dir;
    std::error_code ec;
    if (!dir.empty()) {
      if (std::filesystem::exists(dir, ec)) return std::unexpected("--keystore " + dir + " exists already: give a new folder");
      std::filesystem::create_directories(dir, ec);
      if (ec) return std::unexpected("--keystore " + dir + ": " + ec.message());
      dir = std::filesystem::absolute(dir).string();
    } else {
      dir = (std::filesystem::temp_directory_path() / "flock-keystore-XXXXXX").string();
      if (::mkdtemp(dir.data()) == nullptr) return std::unexpected("--secure: cannot create a temporary folder " + dir);
    }
    std::unique_ptr<ThrowawayKeystore> self(new ThrowawayKeystore(dir, !keep_dir.empty()));
    const std::filesystem::path script = common::data_path("scripts/keystore.sh");
    Supervisor tool(script.parent_path().string(), log_dir, log);
    auto run = [&](const std::string& what, const std::vector<std::string>& args) -> std::expected<void, std::string> {
      const int rc = tool.run_to_end({"keystore-" + what, script.filename().string(), args}, 60.0);
      if (rc != 0) return std::unexpected("--secure: " + script.string() + " failed for " + what + " (exit " +
                                          std::to_string(rc) + "; see " + log_dir + "/keystore-" + what + ".log)");
      return {};
    };
    if (auto ok = run("create", {"create", self->dir_}); !ok) return std::unexpected(ok.error());
    std::vector<std::pair<std::string, std::vector<std::string>>> enclaves{{"monitor", {"operator"}}, {"view", {"operator"}}, {"sim", {"sim"}},
                                                                           {"leader", {"leader", "--id", "1"}}};
    for (int id = 2; id <= vehicles; ++id) enclaves.push_back({vehicle_name(id), {"agent", "--id", std::to_string(id)}});
    for (const auto& [name, role] : enclaves) {
      std::vector<std::string> args{"enclave", self->dir_, name};
      args.insert(args.end(), role.begin(), role.end());
      if (auto ok = run(name, args); !ok) return std::unexpected(ok.error());
    }
    log->info("--secure: throwaway keystore {} ({} enclaves)", self->dir_, enclaves.size());
    return self;
  }
  ~ThrowawayKeystore() {
    std::error_code ec;
    if (!keep_) std::filesystem::remove_all(dir_, ec);
  }
  std::string enclave(const std::string& name) const { return dir_ + "/enclaves/" + name; }

 private:
  ThrowawayKeystore(std::string dir, bool keep) : dir_(std::move(dir)), keep_(keep) {}
  std::string dir_;
  bool keep_;
};

std::expected<void, std::string> write_supervisor_json(const std::string& path, const Supervisor& sup,
                                                      const std::vector<Fault>& faults, double start_wall_s,
                                                      bool interrupted) {
  common::Json doc = common::Json::object();
  doc["start_wall_s"] = common::json_number(start_wall_s, 4);
  doc["interrupted"] = interrupted;
  doc["unexpected_exits"] = sup.unexpected_exits();
  common::Json children = common::Json::array();
  for (const auto& [name, rec] : sup.children()) {
    children.push_back(
        {{"name", name}, {"starts", rec.starts}, {"last_exit", rec.last_exit}, {"expected_exit", rec.expected_exit}});
  }
  doc["children"] = std::move(children);
  common::Json list = common::Json::array();
  for (const auto& f : faults) {
    list.push_back({{"t_s", common::json_number(f.t_s)}, {"action", f.action}, {"id", f.id}, {"done", f.done}});
  }
  doc["faults"] = std::move(list);
  return common::write_file_atomically(path, common::json_text(doc));
}

/// An earlier run in `dir` is refused, or with `force` deleted (its logs and status too unless attached).
std::expected<void, std::string> claim_run_folder(const std::string& dir, bool force, bool attach) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<std::string> earlier;
  for (const char* f : {"timeseries.csv", "summary.json", "supervisor.json"}) {
    if (fs::exists(fs::path(dir) / f, ec)) earlier.emplace_back(f);
  }
  if (earlier.empty()) return {};
  if (!force) {
    return std::unexpected("run folder '" + dir + "' holds an earlier run (" + earlier.front() +
                           "): choose another --out, or pass --force to replace it");
  }
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const auto name = entry.path().filename().string();
    const auto ext = entry.path().extension().string();
    const bool run_file = name == "timeseries.csv" || name == "summary.json" || name == "supervisor.json" ||
                          name == "plot.log" || ext == ".png" || ext == ".pdf" || ext == ".svg" || ext == ".tmp";
    const bool child_dir = !attach && (name == "logs" || name == "status");
    if (run_file || child_dir) fs::remove_all(entry.path(), ec);
    if (ec) return std::unexpected("--force: cannot delete '" + entry.path().string() + "': " + ec.message());
  }
  return {};
}

}  // namespace

std::expected<Fault, std::string> parse_fault(const std::string& text) {
  const auto a = text.find(':');
  const auto b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos) return std::unexpected("fault '" + text + "': expected T:ACTION:ID");
  Fault f;
  auto t_s = parse::double_in(text.substr(0, a), "T", 0.0, 1e6);
  if (!t_s) return std::unexpected("fault '" + text + "': " + t_s.error());
  auto id = parse::vehicle_id(text.substr(b + 1), "ID");
  if (!id) return std::unexpected("fault '" + text + "': " + id.error());
  f.t_s = *t_s;
  f.id = *id;
  f.action = text.substr(a + 1, b - a - 1);
  if (f.action != "kill" && f.action != "restart" && f.action != "drop-pose") {
    return std::unexpected("fault '" + text + "': ACTION is kill, restart or drop-pose");
  }
  return f;
}

int run_swarm(const SwarmOptions& o, app::StopSignal& stop) {
  auto dds_opts = dds::apply_common_options(o.common, "flock-swarm", dds::RecoveryRank::kTool);
  if (!dds_opts) return std::fprintf(stderr, "%s\n", dds_opts.error().c_str()), 2;
  dds_opts->drop_data_percent = 0;  // injected faults are for the vehicles; the monitor measures them
  dds_opts->state_delay_s = 0.0;
  auto log = app::make_logger("swarm");
  auto preset = dds::load_preset(o.common);
  if (!preset) return log->error("{}", preset.error().message), 2;
  std::vector<Fault> faults;
  for (const auto& t : o.faults) {
    auto f = parse_fault(t);
    if (!f) return log->error("{}", f.error()), 2;
    if (f->id < 1 || f->id > o.vehicles) return log->error("fault '{}': no vehicle {}", t, f->id), 2;
    faults.push_back(*f);
  }
  std::vector<std::pair<int, std::string>> vehicle_args;
  for (const auto& t : o.vehicle_args) {
    const auto eq = t.find('=');
    auto id = parse::vehicle_id(eq == std::string::npos ? t : t.substr(0, eq), "N");
    if (eq == std::string::npos || !id || eq + 1 == t.size())
      return log->error("--vehicle-arg '{}': expected N=FLAG{}", t, id ? "" : " (" + id.error() + ")"), 2;
    if (*id < 1 || *id > o.vehicles) return log->error("--vehicle-arg '{}': no vehicle {}", t, *id), 2;
    vehicle_args.emplace_back(*id, t.substr(eq + 1));
  }
  if (!o.keystore_dir.empty() && !o.secure) return log->error("--keystore goes with --secure"), 2;
  if (o.secure && (o.attach || !o.common.security_enclave.empty())) {
    return log->error("--secure makes a keystore for the processes flock-swarm starts: without --attach, and "
                      "without --security (an attached monitor takes --security DIR/enclaves/NAME of an operator)"),
           2;
  }
  if (!o.secure && !o.attach && !o.common.security_enclave.empty()) {
    return log->error("--security gives one enclave, but flock-swarm starts every vehicle and each needs its own: "
                      "use --secure (a throwaway keystore), or --attach to a swarm started by hand"),
           2;
  }
  if (auto claimed = claim_run_folder(o.out_dir, o.force, o.attach); !claimed) return log->error("{}", claimed.error()), 2;
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir + "/logs", ec);
  std::filesystem::create_directories(o.out_dir + "/status", ec);
  if (ec) return log->error("cannot create {}: {}", o.out_dir, ec.message()), 2;
  std::unique_ptr<ThrowawayKeystore> keystore;
  if (o.secure) {
    auto made = ThrowawayKeystore::create(o.vehicles, o.keystore_dir, o.out_dir + "/logs", log);
    if (!made) return log->error("{}", made.error()), 1;
    keystore = std::move(*made);
    dds_opts->security_enclave = keystore->enclave("monitor");
  }
  // Every child: the common flags, and with --secure its own enclave.
  auto child = [&](const std::string& name, const std::string& binary) {
    ChildSpec c{name, binary, common_args(o.common)};
    if (keystore) c.args.insert(c.args.end(), {"--security", keystore->enclave(name)});
    return c;
  };

  common::RunInfo info;
  info.controller = o.controller.empty() ? preset->controller : o.controller;
  info.preset = preset->name;
  info.scenario = preset->scenario.name;
  info.seed = o.seed;
  info.dt_s = preset->mrf.period_s;
  info.desired_distance_m = preset->mrf.desired_distance_m();
  info.collision_radius_m = preset->mrf.collision_radius_m;
  auto monitor = Monitor::create(*dds_opts, *preset, info);
  if (!monitor) return log->error("monitor: {}", monitor.error().message), 1;
  if (auto streaming = (*monitor)->recorder().stream_to(o.out_dir); !streaming) {
    return log->error("{}", streaming.error()), 1;
  }

  Supervisor sup(o.bin_dir.empty() ? self_dir() : o.bin_dir, o.out_dir + "/logs", log);
  const std::string status_dir = o.out_dir + "/status/";
  if (o.view_port > 0) {
    ChildSpec view = child("view", "flock-view");
    view.args.insert(view.args.end(), {"--port", std::to_string(o.view_port)});
    view.args.insert(view.args.end(), o.view_args.begin(), o.view_args.end());
    if (!sup.start(view)) return 1;
    std::printf("flock-view: http://127.0.0.1:%d/ (Foxglove: ws://127.0.0.1:%d)\n", o.view_port, o.view_port);
    std::fflush(stdout);
  }
  if (!o.attach) {
    ChildSpec sim = child("sim", "flock-sim");
    // One insert of std::strings: a range-for over {"…", to_string(…).c_str()} read the
    // temporary string after its end of life (ASan: stack-use-after-scope).
    sim.args.insert(sim.args.end(), {"--vehicles", std::to_string(o.vehicles), "--seed", std::to_string(o.seed),
                                     "--status-file", status_dir + "sim.json"});
    if (o.pose_rate_hz > 0) sim.args.insert(sim.args.end(), {"--pose-rate-hz", std::to_string(o.pose_rate_hz)});
    for (const auto& f : faults) {
      if (f.action == "drop-pose") sim.args.insert(sim.args.end(), {"--drop-pose", fmt::format("{}@{}", f.id, f.t_s)});
    }
    if (!sup.start(sim)) return 1;
    stop.wait_for(std::chrono::duration<double>(o.start_stagger_s));
  }
  for (int id = 1; id <= o.vehicles && !stop.stopped() && !o.attach; ++id) {
    ChildSpec c = child(vehicle_name(id), id == 1 ? "flock-leader" : "flock-agent");
    c.args.insert(c.args.end(), {"--id", std::to_string(id), "--status-file", status_dir + vehicle_name(id) + ".json"});
    if (id != 1) {
      if (!o.controller.empty()) c.args.insert(c.args.end(), {"--controller", o.controller});
      c.args.insert(c.args.end(), o.agent_args.begin(), o.agent_args.end());
    }
    for (const auto& [vehicle, flag] : vehicle_args)
      if (vehicle == id) c.args.push_back(flag);
    if (!sup.start(c)) return sup.stop_all(), 1;
    stop.wait_for(std::chrono::duration<double>(o.start_stagger_s));
  }

  // Wait for every vehicle, then START. A process that dies meanwhile fails the run at once.
  const double wait0 = app::mono_now_s();
  bool start_timed_out = false;
  // Assembled: the monitor hears every vehicle and, when the vehicles are ours, each of them is
  // connected to every other one on DDS (a secure pair that has not authenticated yet is not).
  auto assembled = [&] {
    return (*monitor)->vehicles_alive(app::mono_now_s()) >= o.vehicles &&
           (o.attach || not_connected(status_dir, o.vehicles).empty());
  };
  while (!stop.stopped() && !assembled()) {
    if (sup.reap() > 0) {
      for (const auto& [name, rec] : sup.children()) {
        if (!rec.running && !rec.expected_exit) {
          log->error("{} died during start-up ({}): {}", name, rec.last_exit,
                     rec.reason.empty() ? "no message in its log" : rec.reason);
        }
      }
      sup.stop_all();
      return 1;
    }
    if (app::mono_now_s() - wait0 > o.start_timeout_s) {
      // Not assembled: the vehicles the monitor does not hear, and those not connected to every
      // vehicle the monitor hears (a secure pair not authenticated, a lost link).
      const double now_s = app::mono_now_s();
      std::vector<std::string> problems;
      std::set<int> missing;
      for (int id = 1; id <= o.vehicles; ++id) {
        const std::string why = (*monitor)->why_missing(static_cast<std::uint32_t>(id), participant_name(id), now_s);
        if (why.empty()) continue;
        missing.insert(id);
        problems.push_back(fmt::format("vehicle {} ({}): {}", id, vehicle_name(id), why));
      }
      if (!o.attach) {
        for (auto [id, unseen] : not_connected(status_dir, o.vehicles)) {
          std::erase_if(unseen, [&](int other) { return missing.contains(other); });
          if (missing.contains(id) || unseen.empty()) continue;
          problems.push_back(fmt::format("vehicle {} ({}) is not connected to vehicle(s) {} on DDS: not "
                                         "discovered, or not authenticated (its status file lists its DDS peers)",
                                         id, vehicle_name(id), fmt::join(unseen, ", ")));
        }
      }
      const int n = static_cast<int>(problems.size());
      if (n == 0) break;  // assembled just now
      if (n > o.allow_missing) {
        for (const auto& p : problems) log->error("not assembled: {}", p);
        log->error("{} of {} vehicles not assembled after {:.0f} s (--allow-missing {}): not starting; see {}/logs",
                   n, o.vehicles, o.start_timeout_s, o.allow_missing, o.out_dir);
        (*monitor)->leave_domain();
        sup.stop_all();
        return 1;
      }
      for (const auto& p : problems) log->warn("starting without {}", p);
      log->warn("starting with {} of {} vehicles assembled (--allow-missing {})", o.vehicles - n, o.vehicles,
                o.allow_missing);
      start_timed_out = true;
      break;
    }
    stop.wait_for(std::chrono::milliseconds(100));
  }
  const double discovery_s = app::mono_now_s() - wait0;
  const int vehicles_up = (*monitor)->vehicles_alive(app::mono_now_s());
  log->info("{} vehicles up after {:.1f} s: START", vehicles_up, discovery_s);
  (*monitor)->send_mission(failsafe::Mission::kStart);
  const double start_s = app::mono_now_s();
  const double start_wall_s = static_cast<double>(app::wall_now_ns()) * 1e-9;

  const double dt = preset->mrf.period_s;
  double next_sample = start_s;
  double next_print = start_s;
  bool limiter_csv = true;
  while (!stop.stopped()) {
    const double now = app::mono_now_s();
    const double t = now - start_s;
    if (t >= o.duration_s) break;
    if (now >= next_sample) {
      (*monitor)->sample(t, now);
      next_sample += dt;
      if (next_sample < now) next_sample = now + dt;
    }
    for (auto& f : faults) {
      if (f.done || t < f.t_s || f.action == "drop-pose") continue;
      f.done = true;
      if (f.action == "kill") sup.kill(vehicle_name(f.id));
      else if (f.action == "restart") sup.restart(vehicle_name(f.id));
    }
    if (now >= next_print) {
      sup.reap();
      if (!(*monitor)->recorder().flush() && limiter_csv) {
        limiter_csv = false;
        log->error("timeseries.csv: a write failed; the run continues, its CSV is incomplete");
      }
      const auto p = (*monitor)->progress(now);
      std::string modes;
      for (const auto& [m, n] : p.modes) modes += fmt::format(" {} {}", m, n);
      std::printf("t=%6.1f s |%s | order %s | d_min %s\n", t, modes.c_str(),
                  p.have_metrics ? fmt::format("{:.3f}", p.order).c_str() : "-",
                  p.have_metrics ? fmt::format("{:.3f} m", p.d_min_m).c_str() : "-");
      std::fflush(stdout);
      next_print += 1.0;
    }
    stop.wait_for(std::chrono::duration<double>(std::max(0.0, std::min(next_sample, next_print) - app::mono_now_s())));
  }
  const bool interrupted = stop.stopped();
  if (interrupted) log->warn("interrupted: writing what was recorded and stopping every process");
  for (auto& f : faults) f.done = f.done || f.action == "drop-pose";

  auto extras = (*monitor)->extras();
  // Start-up: the last process spawned to every vehicle's state heard by the monitor.
  extras["discovery_s"] = start_timed_out ? std::numeric_limits<double>::quiet_NaN() : discovery_s;
  (*monitor)->leave_domain();  // before the vehicles stop (Monitor::leave_domain says why)
  sup.reap();
  sup.stop_all();
  auto sup_written = write_supervisor_json(o.out_dir + "/supervisor.json", sup, faults, start_wall_s, interrupted);
  auto written = (*monitor)->recorder().write(o.out_dir, o.plot, extras, interrupted);
  if (!sup_written) return log->error("cannot write the run folder: {}", sup_written.error()), 1;
  if (!written) return log->error("cannot write the run folder: {}", written.error()), 1;
  const auto& s = *written;
  log->info("run folder {}: order mean {:.3f}, d_min {:.3f} m, unsafe steps {}, latency p50/p99 {:.0f}/{:.0f} us, "
            "deadline misses {:.0f}, rejected {:.0f}",
            o.out_dir, s.order_mean, s.d_min_m, s.unsafe_steps, extras.at("latency_us_p50"),
            extras.at("latency_us_p99"), extras.at("deadline_misses"), extras.at("samples_rejected"));
  return 0;
}

}  // namespace flock::swarm
