#include "ctl.hpp"

#include "flock/common/config.hpp"
#include "flock/common/exit_code.hpp"

#include "flock/common/dds/cli.hpp"
#include "flock/common/app/clock.hpp"
#include "flock/common/dds/convert.hpp"
#include "flock/common/app/logging.hpp"
#include "flock/common/app/run_shell.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <tuple>
#include <thread>

namespace flock::ctl {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
// Readers request a deadline of 3·Δt; a writer must offer one at least as short to be matched.
const dds::EndpointOptions kOfferedDeadline = dds::with_deadline(0.01);

std::string vec(const msg::Vector3& v) { return fmt::format("({:.3f}, {:.3f}, {:.3f})", v.x(), v.y(), v.z()); }
std::string mode(msg::Mode m) { return std::string(failsafe::to_string(dds::from_msg(m))); }

/// Waits until the writer's matched-reader count is >= expect, or has not changed for settle_s.
template <class Msg>
int wait_for_readers(const dds::Writer<Msg>& w, int expect, double max_wait_s, double settle_s = 0.7) {
  const auto t0 = Clock::now();
  int last = -1;
  auto changed = t0;
  while (true) {
    const int n = w.matched_readers();
    if (n != last) {
      last = n;
      changed = Clock::now();
    }
    const double since = std::chrono::duration<double>(Clock::now() - changed).count();
    const double total = std::chrono::duration<double>(Clock::now() - t0).count();
    if ((expect > 0 && n >= expect) || (expect <= 0 && n > 0 && since >= settle_s) || total >= max_wait_s) return n;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

struct MissionArgs {
  std::uint32_t id = 0;       ///< 0 = all
  int expect_readers = 0;
  double wait_s = 3.0;
  double result_wait_s = 3.0;
  int expect_vehicles = 0;    ///< id 0: fail unless at least this many vehicles show the result
  double stamp_offset_s = 0;  ///< tests: stamps as from a host whose clock is this far ahead
  double linger_s = 0;        ///< tests: keep the writer (and its history) this long after the result
};

struct Ctx {
  dds::CommonOptions common;
  std::unique_ptr<dds::Participant> participant;
  std::shared_ptr<spdlog::logger> log;
};

/// Closes the participant when it goes out of scope. Declared after the locals that a command's
/// reader callbacks write to, so that no callback runs once they are gone: a state that arrived
/// after send_mission had returned wrote into its freed map ("malloc(): unaligned tcache chunk
/// detected", flock-ctl takeoff in a fresh clone's lab_natnet_loss).
struct CloseOnExit {
  Ctx& c;
  explicit CloseOnExit(Ctx& ctx) : c(ctx) {}
  CloseOnExit(const CloseOnExit&) = delete;
  CloseOnExit& operator=(const CloseOnExit&) = delete;
  ~CloseOnExit() {
    if (c.participant) c.participant->close();
  }
};

int connect(Ctx& c) {
  auto o = dds::apply_common_options(c.common, "flock-ctl", dds::RecoveryRank::kTool);
  if (!o) return std::fprintf(stderr, "%s\n", o.error().c_str()), 2;
  c.log = app::make_logger("ctl");
  auto p = dds::Participant::create(*o);
  if (!p) return c.log->error("{}", p.error().message), dds::exit_code(p.error().code);
  c.participant = std::move(*p);
  return 0;
}

/// What a vehicle's state shows once it has applied `kind`; nullopt: nothing to wait for.
std::optional<std::string> result_of(failsafe::Mission kind, const msg::UavState& s) {
  const failsafe::Mode m = dds::from_msg(s.mode());
  const failsafe::Reason r = dds::from_msg(s.reason());
  switch (kind) {
    case failsafe::Mission::kEmergencyStop:
      return m == failsafe::Mode::kEmergency ? std::optional<std::string>{} : mode(s.mode());
    case failsafe::Mission::kLand:
      return m == failsafe::Mode::kLanding || m == failsafe::Mode::kLanded ? std::optional<std::string>{} : mode(s.mode());
    case failsafe::Mission::kHold:
    case failsafe::Mission::kJog:
      return m == failsafe::Mode::kHold ? std::optional<std::string>{} : mode(s.mode());
    case failsafe::Mission::kStart:
      // Started, possibly held by a failsafe (leader or own pose lost), which the mode machine owns.
      if (m == failsafe::Mode::kFlocking || (m == failsafe::Mode::kHold && (r == failsafe::Reason::kLeaderLost || r == failsafe::Reason::kPoseLost))) {
        return std::nullopt;
      }
      return mode(s.mode());
    case failsafe::Mission::kTakeoff: return std::nullopt;
  }
  return std::nullopt;
}

int send_mission(Ctx& c, failsafe::Mission kind, const MissionArgs& a, const core::Vec3& jog_v, double jog_s) {
  if (int rc = connect(c)) return rc;
  std::mutex states_mutex;
  std::map<std::uint32_t, msg::UavState> states;
  const CloseOnExit close_first{c};  // before states and its mutex go
  dds::ReaderCallbacks<msg::UavState> state_cb;
  state_cb.on_sample = [&](const msg::UavState& s, const auto&) {
    std::lock_guard lock(states_mutex);
    states[s.id()] = s;
  };
  if (auto r = c.participant->make_reader<msg::UavState>(state_cb); !r) return c.log->error("{}", r.error().message), 1;
  auto w = c.participant->make_writer<msg::MissionCommand>();
  if (!w) return c.log->error("{}", w.error().message), 1;
  const int readers = wait_for_readers(*w, a.expect_readers, a.wait_s);
  if (readers == 0) c.log->warn("no mission reader matched within {:.1f} s; sending anyway", a.wait_s);
  const auto offset_ns = static_cast<std::int64_t>(std::llround(a.stamp_offset_s * 1e9));
  msg::MissionCommand m;
  m.target_id(a.id);
  m.kind(dds::to_msg(kind));
  m.seq(1);  // the first (and only) sample of this writer
  m.jog_velocity_enu_mps(dds::to_msg(jog_v));
  m.jog_duration_s(jog_s);
  const std::int64_t sent_ns = app::wall_now_ns();
  m.stamp_ns(sent_ns + offset_ns);
  if (!w->write_waiting(m)) return c.log->error("the mission could not be written within 2 s"), 1;
  const bool acked = w->wait_for_acknowledgments(3.0);
  const std::string name = std::string(failsafe::to_string(kind));
  std::printf("%s sent to %s at wall %.6f s; %d reader(s) matched, %s\n", name.c_str(),
              a.id == 0 ? "all" : fmt::format("vehicle {}", a.id).c_str(), static_cast<double>(sent_ns) * 1e-9, readers,
              acked ? "all acknowledged" : "NOT all acknowledged within 3 s");
  std::fflush(stdout);
  // Tests: the mission stays in this writer's transient-local history for readers that join later.
  const auto linger = [&](int rc) {
    if (a.linger_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(a.linger_s));
    return rc;
  };
  if (kind == failsafe::Mission::kTakeoff) return linger(acked ? 0 : 1);

  // Acknowledged is not obeyed: wait until every targeted vehicle's state shows the result.
  auto pending = [&] {
    std::lock_guard lock(states_mutex);
    std::map<std::uint32_t, std::string> out;  // id -> what its state shows instead
    if (a.id != 0) {
      const auto it = states.find(a.id);
      if (it == states.end()) out[a.id] = "no state";
      else if (auto bad = result_of(kind, it->second)) out[a.id] = *bad;
      return std::make_pair(out, std::size_t{1});
    }
    for (const auto& [id, s] : states) {
      if (auto bad = result_of(kind, s)) out[id] = *bad;
    }
    return std::make_pair(out, states.size());
  };
  const auto t0 = Clock::now();
  auto [left, targeted] = pending();
  while ((!left.empty() || (a.id == 0 && static_cast<int>(targeted) < a.expect_vehicles)) &&
         std::chrono::duration<double>(Clock::now() - t0).count() < a.result_wait_s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::tie(left, targeted) = pending();
  }
  const double took_s = std::chrono::duration<double>(Clock::now() - t0).count();
  bool ok = left.empty() && targeted > 0;
  if (a.id == 0 && static_cast<int>(targeted) < a.expect_vehicles) {
    ok = false;
    std::printf("only %zu of the %d expected vehicles seen\n", targeted, a.expect_vehicles);
  }
  if (ok) {
    std::printf("%zu of %zu vehicle(s) show %s (%.2f s)\n", targeted, targeted, name.c_str(), took_s);
  } else {
    std::string names;
    for (const auto& [id, shows] : left) names += fmt::format("{}vehicle {} ({})", names.empty() ? "" : ", ", id, shows);
    if (targeted == 0) names = "no vehicle state seen";
    std::printf("NOT applied within %.1f s: %zu of %zu vehicle(s) do not show %s: %s\n", a.result_wait_s, left.size(),
                targeted, name.c_str(), names.c_str());
  }
  return linger(ok && acked ? 0 : 1);
}

template <class Msg>
int echo(Ctx& c, const std::function<std::string(const Msg&)>& show, int count, double duration_s) {
  app::StopSignal stop;  // before the participant: its callbacks use these locals
  app::install_stop_handlers(stop);
  std::mutex m;
  int seen = 0;
  if (int rc = connect(c)) return rc;
  const CloseOnExit close_first{c};  // before m, seen and stop go
  dds::ReaderCallbacks<Msg> cb;
  cb.on_sample = [&](const Msg& s, const auto&) {
    std::lock_guard lock(m);
    if (count > 0 && seen >= count) return;
    std::printf("%s\n", show(s).c_str());
    std::fflush(stdout);
    if (++seen == count) stop.stop();
  };
  if (auto r = c.participant->make_reader<Msg>(cb); !r) return c.log->error("{}", r.error().message), 1;
  stop.wait_for(std::chrono::duration<double>(duration_s > 0 ? duration_s : 1e9));
  return 0;
}

int status(Ctx& c, double wait_s) {
  if (int rc = connect(c)) return rc;
  std::mutex m;
  std::map<std::uint32_t, msg::UavState> latest;
  CloseOnExit close_first{c};  // before latest and m go
  dds::ReaderCallbacks<msg::UavState> cb;
  cb.on_sample = [&](const msg::UavState& s, const auto&) {
    std::lock_guard lock(m);
    latest[s.id()] = s;
  };
  if (auto r = c.participant->make_reader<msg::UavState>(cb); !r) return c.log->error("{}", r.error().message), 1;
  std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
  const auto peers = c.participant->peers();
  c.participant->close();  // no callback writes to `latest` while it is printed
  std::lock_guard lock(m);
  std::printf("%-4s %-8s %-10s %-14s %-28s %-24s %-8s %-8s %s\n", "id", "role", "mode", "reason", "position_enu_m",
              "velocity_enu_mps", "misses", "rejected", "neighbours");
  for (const auto& [id, s] : latest) {
    std::string n;
    for (auto x : s.neighbour_ids()) n += (n.empty() ? "" : ",") + std::to_string(x);
    std::printf("%-4u %-8s %-10s %-14s %-28s %-24s %-8u %-8u %s\n", id, s.role() == msg::ROLE_LEADER ? "leader" : "follower",
                mode(s.mode()).c_str(), std::string(failsafe::to_string(dds::from_msg(s.reason()))).c_str(),
                vec(s.position_enu_m()).c_str(), vec(s.velocity_enu_mps()).c_str(), s.deadline_misses(),
                s.samples_rejected(), n.c_str());
  }
  if (latest.empty()) std::printf("(no vehicle seen in %.1f s on domain %d, swarm '%s')\n", wait_s, c.common.domain_id,
                                  c.common.swarm.c_str());
  // Who this flock-ctl cannot see: the participants it discovered and their authentication.
  std::printf("\n%-22s %-12s %-8s %-40s %s\n", "dds peer", "state", "for_s", "subject", "guid");
  for (const auto& p : peers)
    std::printf("%-22s %-12s %-8.1f %-40s %s\n", p.id.name.c_str(), dds::to_string(p.state), p.since_s,
                p.id.subject.empty() ? "-" : p.id.subject.c_str(), p.id.guid.c_str());
  return 0;
}

int inject(Ctx& c, const std::string& topic, const std::string& kind, std::uint32_t id, int count, double rate_hz,
           const std::vector<double>& at_m) {
  if (int rc = connect(c)) return rc;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto bad_vec = [&](double x) {
    msg::Vector3 v;
    v.x(x);
    v.y(0.0);
    v.z(1.0);
    return v;
  };
  const double value = kind == "nan" ? nan : kind == "range" ? 1e6 : 0.5;
  const std::uint32_t sample_id = kind == "bad-id" ? 9999u : id;
  auto wait_match = [&](const auto& w) { wait_for_readers(w, 0, 3.0); };
  // States also go to every cell ("<swarm>.c.*"), poses to every vehicle's pose partition
  // ("<swarm>.p.*"): the agents read others' states from the cells around them and every pose on
  // "pose" from their own pose partition (spatial partitions, docs/swarm.md), wherever they are.
  // (The cells carry no "pose": the airframe copies there are on "airframe_pose".)
  dds::PartitionedPublisher* everywhere = nullptr;
  if (!c.common.ros2_names && (topic == "pose" || topic == "state")) {
    const dds::Naming naming = c.participant->options().naming();
    auto pub = c.participant->make_publisher(
        {topic == "pose" ? dds::every_pose_partition(naming) : dds::every_cell_partition(naming)});
    if (!pub) return c.log->error("{}", pub.error().message), 1;
    everywhere = *pub;
  }
  int sent = 0;
  if (kind == "airframe" && (topic != "pose" || at_m.size() != 3)) {
    return c.log->error("inject --kind airframe goes with --topic pose and --at X,Y,Z (m, ENU)"), 2;
  }
  if (topic == "pose") {
    auto w = c.participant->make_writer<msg::MocapPose>(kOfferedDeadline, everywhere);
    if (!w) return c.log->error("{}", w.error().message), 1;
    wait_match(*w);
    for (int i = 0; i < count; ++i) {
      msg::MocapPose p;
      p.id(sample_id);
      p.stamp_ns(app::wall_now_ns());
      p.position_enu_m(bad_vec(value));
      if (kind == "airframe") {  // a valid, tracked pose of an airframe hovering at --at
        msg::Vector3 a;
        a.x(at_m[0]);
        a.y(at_m[1]);
        a.z(at_m[2]);
        p.position_enu_m(a);
      }
      msg::Quaternion q;
      q.w(1.0);
      p.orientation(q);
      p.tracking_valid(true);
      sent += w->write(p) ? 1 : 0;
      std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / rate_hz));
    }
  } else if (topic == "state") {
    auto w = c.participant->make_writer<msg::UavState>(kOfferedDeadline, everywhere);
    if (!w) return c.log->error("{}", w.error().message), 1;
    wait_match(*w);
    for (int i = 0; i < count; ++i) {
      msg::UavState s;
      s.id(sample_id);
      s.role(msg::ROLE_FOLLOWER);
      s.mode(msg::MODE_FLOCKING);
      s.stamp_ns(app::wall_now_ns());
      s.position_enu_m(bad_vec(kind == "duplicate-id" ? 0.0 : value));
      sent += w->write(s) ? 1 : 0;
      std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / rate_hz));
    }
  } else if (topic == "velocity_command") {
    auto w = c.participant->make_writer<msg::VelocityCommand>(kOfferedDeadline);
    if (!w) return c.log->error("{}", w.error().message), 1;
    wait_match(*w);
    for (int i = 0; i < count; ++i) {
      msg::VelocityCommand v;
      v.id(sample_id);
      v.stamp_ns(app::wall_now_ns());
      v.velocity_enu_mps(bad_vec(value));
      // "mode": a mode no IDL value has; "emergency": motors off, as an e-stopped agent sends.
      v.mode(kind == "mode" ? static_cast<msg::Mode>(17) : kind == "emergency" ? msg::MODE_EMERGENCY : msg::MODE_FLOCKING);
      if (kind == "emergency") v.velocity_enu_mps(msg::Vector3{});
      sent += w->write(v) ? 1 : 0;
      std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / rate_hz));
    }
  } else {
    return c.log->error("inject: --topic is pose, state or velocity_command"), 2;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::printf("injected %d %s sample(s) of kind %s (id %u)\n", sent, topic.c_str(), kind.c_str(), sample_id);
  return 0;
}

}  // namespace

int run_ctl(int argc, char** argv) {
  CLI::App app{"flock-ctl: mission commands, jog, echo, status and fault injection for a flock swarm"};
  Ctx c;
  dds::add_common_options(app, c.common);
  app.require_subcommand(1);
  app.fallthrough();  // common flags may follow the subcommand
  MissionArgs margs;
  std::uint32_t& id = margs.id;
  std::map<std::string, failsafe::Mission> missions{{"takeoff", failsafe::Mission::kTakeoff},
                                               {"start", failsafe::Mission::kStart},
                                               {"hold", failsafe::Mission::kHold},
                                               {"land", failsafe::Mission::kLand},
                                               {"estop", failsafe::Mission::kEmergencyStop}};
  std::map<std::string, CLI::App*> mission_cmds;
  for (const auto& [name, kind] : missions) {
    auto* sub = app.add_subcommand(name, name == "estop" ? "EMERGENCY_STOP: every targeted vehicle stops, motors off"
                                                         : std::string(failsafe::to_string(kind)) + " mission command");
    sub->add_option("--id", id, "Target vehicle (0 = all)")->capture_default_str();
    mission_cmds[name] = sub;
  }
  double vx = 0, vy = 0, vz = 0, jog_s = 2.0;
  auto* jog = app.add_subcommand("jog", "Hold one vehicle and fly it at a velocity for --duration s");
  jog->add_option("--id", id, "Vehicle")->required();
  jog->add_option("--vx", vx, "m/s, ENU")->capture_default_str();
  jog->add_option("--vy", vy, "m/s, ENU")->capture_default_str();
  jog->add_option("--vz", vz, "m/s, ENU")->capture_default_str();
  jog->add_option("--duration", jog_s, "s")->capture_default_str();
  mission_cmds["jog"] = jog;
  for (const auto& [name, sub] : mission_cmds) {
    sub->add_option("--expect-readers", margs.expect_readers, "Send once this many mission readers matched (0: when settled)");
    sub->add_option("--wait-s", margs.wait_s, "Longest wait for readers")->capture_default_str()->check(CLI::Range(0.0, 600.0));
    if (name == "takeoff") continue;
    sub->add_option("--result-wait-s", margs.result_wait_s,
                    "Longest wait for every targeted vehicle's state to show the result (exit 1 naming those that do not)")
        ->capture_default_str()->check(CLI::Range(0.0, 600.0));
    sub->add_option("--expect-vehicles", margs.expect_vehicles, "With --id 0: at least this many vehicles must show the result")
        ->check(CLI::Range(0, 254));
  }
  for (const auto& [name, sub] : mission_cmds) {
    sub->add_option("--stamp-offset-s", margs.stamp_offset_s,
                    "Tests only: shift the mission's stamp, as sent by a host whose clock is this far ahead")
        ->group("Testing")->check(CLI::Range(-1e6, 1e6));
    sub->add_option("--linger-s", margs.linger_s,
                    "Tests only: stay this long after sending, so the mission stays in this writer's history "
                    "for readers that match later")
        ->group("Testing")->check(CLI::Range(0.0, 3600.0));
  }

  std::string topic;
  int count = 0;
  double duration_s = 0;
  auto* echo_cmd = app.add_subcommand("echo", "Print samples of a topic");
  echo_cmd->add_option("topic", topic, "pose, state, velocity_command, mission_command, metrics, vehicle_status")
      ->required();
  echo_cmd->add_option("--count", count, "Stop after this many samples");
  echo_cmd->add_option("--duration", duration_s, "Stop after this many seconds");

  double status_wait_s = 1.5;
  auto* status_cmd = app.add_subcommand("status", "Every vehicle's latest state");
  status_cmd->add_option("--wait-s", status_wait_s, "Listen this long")->capture_default_str();

  std::string inj_topic = "pose", inj_kind = "nan";
  std::uint32_t inj_id = 2;
  int inj_count = 5;
  double inj_rate = 10;
  auto* inject_cmd = app.add_subcommand("inject", "Publish bad samples (tests): NaN, out of range, bad or duplicate id");
  inject_cmd->add_option("--topic", inj_topic, "pose, state or velocity_command")->capture_default_str()
      ->check(CLI::IsMember({"pose", "state", "velocity_command"}));
  inject_cmd->add_option("--kind", inj_kind,
                         "nan, range, bad-id, duplicate-id; velocity_command also: mode (unknown mode), emergency; "
                         "pose also: airframe (valid poses at --at)")
      ->capture_default_str()->check(CLI::IsMember({"nan", "range", "bad-id", "duplicate-id", "mode", "emergency", "airframe"}));
  std::vector<double> inj_at_m;
  inject_cmd->add_option("--at", inj_at_m, "With --kind airframe: X,Y,Z (m, ENU) of an airframe whose pose alone is published")
      ->delimiter(',')->expected(3)->check(app::finite_in(-1000.0, 1000.0));
  inject_cmd->add_option("--id", inj_id, "Vehicle id the samples claim")->capture_default_str();
  inject_cmd->add_option("--count", inj_count)->capture_default_str();
  inject_cmd->add_option("--rate-hz", inj_rate)->capture_default_str();
  std::vector<std::string> config_keys;
  auto* config_cmd = app.add_subcommand(
      "config", "Print preset values as the processes resolve them (--preset, --scenario; for scripts), no DDS");
  config_cmd->add_option("--get", config_keys, "section.key, e.g. failsafe.pose_timeout_s (repeatable: one per line)")
      ->required();
  if (auto rc = flock::app::parse_command_line(app, argc, argv)) return *rc;

  if (*config_cmd) {
    auto preset = dds::load_preset(c.common);
    if (!preset) return std::fprintf(stderr, "flock-ctl: %s\n", preset.error().message.c_str()), to_int(ExitCode::kBadInput);
    for (const auto& key : config_keys) {
      auto value = config::preset_value(*preset, key);
      if (!value) return std::fprintf(stderr, "flock-ctl: %s\n", value.error().message.c_str()), to_int(ExitCode::kBadInput);
      std::printf("%s\n", value->c_str());
    }
    return to_int(ExitCode::kOk);
  }

  if (*jog) return send_mission(c, failsafe::Mission::kJog, margs, core::Vec3(vx, vy, vz), jog_s);
  for (const auto& [name, kind] : missions) {
    if (*mission_cmds[name]) return send_mission(c, kind, margs, core::Vec3::Zero(), 0.0);
  }
  if (*status_cmd) return status(c, status_wait_s);
  if (*inject_cmd) return inject(c, inj_topic, inj_kind, inj_id, inj_count, inj_rate, inj_at_m);
  if (*echo_cmd) {
    if (topic == "pose") {
      return echo<msg::MocapPose>(c, [](const msg::MocapPose& s) {
        return fmt::format("pose id {} stamp {} p {} valid {}", s.id(), s.stamp_ns(), vec(s.position_enu_m()), s.tracking_valid());
      }, count, duration_s);
    }
    if (topic == "state") {
      return echo<msg::UavState>(c, [](const msg::UavState& s) {
        return fmt::format("state id {} {} {} stamp {} p {} v {} seq {}", s.id(),
                           s.role() == msg::ROLE_LEADER ? "leader" : "follower", mode(s.mode()), s.stamp_ns(),
                           vec(s.position_enu_m()), vec(s.velocity_enu_mps()), s.control_seq());
      }, count, duration_s);
    }
    if (topic == "velocity_command") {
      return echo<msg::VelocityCommand>(c, [](const msg::VelocityCommand& s) {
        return fmt::format("command id {} {} v* {} u* {}", s.id(), mode(s.mode()), vec(s.velocity_enu_mps()),
                           vec(s.input_ff_enu_mps2()));
      }, count, duration_s);
    }
    if (topic == "mission_command") {
      return echo<msg::MissionCommand>(c, [](const msg::MissionCommand& s) {
        return fmt::format("mission target {} {} seq {}", s.target_id(), failsafe::to_string(dds::from_msg(s.kind())), s.seq());
      }, count, duration_s);
    }
    if (topic == "metrics") {
      return echo<msg::SwarmMetrics>(c, [](const msg::SwarmMetrics& s) {
        return fmt::format("metrics t {:.2f} n {} order {:.3f} d_min {:.3f} d_avg {:.3f} d_max {:.3f} unsafe {}", s.t_s(),
                           s.vehicles(), s.order(), s.d_min_m(), s.d_avg_m(), s.d_max_m(), s.unsafe_count());
      }, count, duration_s);
    }
    if (topic == "vehicle_status") {
      return echo<msg::VehicleStatus>(c, [](const msg::VehicleStatus& s) {
        return fmt::format("status id {} {} battery {:.0f}% link {} commands {}", s.id(), s.bridge_state(), s.battery_pct(),
                           s.link_ok(), s.commands_received());
      }, count, duration_s);
    }
    std::fprintf(stderr, "unknown topic '%s'\n", topic.c_str());
    return 2;
  }
  return 2;
}

}  // namespace flock::ctl
