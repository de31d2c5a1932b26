// flock-dds-ping: the raw Fast DDS round trip on the swarm's own types and QoS, for the system
// benchmark. `--pong` answers every MocapPose with a VelocityCommand carrying its stamp;
// `--ping` publishes poses at --rate-hz for --duration s and reports the round trip
// (p50/p99, µs) as JSON on stdout. Both use the same participant factory and profiles as the nodes.
// Both read through a SQL content filter ("id = N"), which needs the types' TypeObjects: this probe
// alone registers them (flock::idl_typeobject). Like every participant it announces no type
// information (auto_fill off in Participant), so it stays readable by other vendors; with
// --ros2-names the renamed types have no TypeObject and the filter falls back to the plain topic.
#include "flock/common/dds/cli.hpp"
#include "flock/common/app/clock.hpp"
#include "flock/common/app/latency_histogram.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/common/app/run_shell.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <flock/msg/flock_msgsTypeObject.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <mutex>
#include <thread>
#include <vector>

namespace {
/// A figure for the JSON line: null when not measured (no sample came back).
std::string json_number(double v) { return std::isnan(v) ? "null" : fmt::format("{:.1f}", v); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flock-dds-ping: raw Fast DDS round trip on the swarm's types"};
  flock::dds::CommonOptions common;
  bool pong = false;
  double rate_hz = 20.0, duration_s = 10.0;
  std::uint32_t id = 250;
  flock::dds::add_common_options(app, common);
  app.add_flag("--pong", pong, "Answer pings (run this one first)");
  app.add_option("--rate-hz", rate_hz)->capture_default_str();
  app.add_option("--duration", duration_s)->capture_default_str();
  app.add_option("--id", id, "Key used for the ping samples")->capture_default_str();
  if (auto rc = flock::app::parse_command_line(app, argc, argv)) return *rc;
  flock::app::StopSignal stop;  // before the node: it outlives the node's callbacks
  flock::app::install_stop_handlers(stop);  // before any thread
  registerflock_msgsTypes();  // before any participant: the SQL filter looks the types up
  auto opts = flock::dds::apply_common_options(common, pong ? "flock-dds-pong" : "flock-dds-ping",
                                                      flock::dds::RecoveryRank::kTool);
  if (!opts) return std::fprintf(stderr, "%s\n", opts.error().c_str()), 2;
  auto p = flock::dds::Participant::create(*opts);
  if (!p) return std::fprintf(stderr, "%s\n", p.error().message.c_str()), 1;
  auto& participant = **p;
  const std::string filter = "id = " + std::to_string(id);

  if (pong) {
    auto w = participant.make_writer<flock::msg::VelocityCommand>();
    if (!w) return std::fprintf(stderr, "%s\n", w.error().message.c_str()), 1;
    auto writer = *w;
    flock::dds::ReaderCallbacks<flock::msg::MocapPose> cb;
    cb.on_sample = [&writer, id](const flock::msg::MocapPose& s, const auto&) {
      if (s.id() != id) return;
      flock::msg::VelocityCommand c;
      c.id(s.id());
      c.pose_stamp_ns(s.stamp_ns());
      c.stamp_ns(flock::app::wall_now_ns());
      writer.write(c);
    };
    flock::dds::EndpointOptions eo;
    eo.content_filter = filter;
    if (auto r = participant.make_reader<flock::msg::MocapPose>(cb, eo); !r) return 1;
    while (!stop.wait_for(std::chrono::seconds(1))) {
    }
    return 0;
  }

  std::mutex m;
  flock::app::LatencyHistogram rtt_us;
  flock::dds::ReaderCallbacks<flock::msg::VelocityCommand> cb;
  cb.on_sample = [&](const flock::msg::VelocityCommand& c, const auto&) {
    if (c.id() != id || c.mode() != flock::msg::MODE_WAITING) return;
    const double us = static_cast<double>(flock::app::wall_now_ns() - c.pose_stamp_ns()) * 1e-3;
    std::lock_guard lock(m);
    rtt_us.add(us);
  };
  flock::dds::EndpointOptions eo;
  eo.content_filter = filter;
  if (auto r = participant.make_reader<flock::msg::VelocityCommand>(cb, eo); !r) return 1;
  auto w = participant.make_writer<flock::msg::MocapPose>();
  if (!w) return std::fprintf(stderr, "%s\n", w.error().message.c_str()), 1;
  std::this_thread::sleep_for(std::chrono::seconds(2));  // discovery
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0;
  long sent = 0;
  while (!stop.stopped() && std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(duration_s)) {
    flock::msg::MocapPose s;
    s.id(id);
    s.tracking_valid(true);
    s.stamp_ns(flock::app::wall_now_ns());
    w->write(s);
    ++sent;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    std::this_thread::sleep_until(next);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard lock(m);
  std::printf("{\"sent\": %ld, \"received\": %llu, \"rtt_us_p50\": %s, \"rtt_us_p99\": %s, \"one_way_us_p50\": %s}\n",
              sent, static_cast<unsigned long long>(rtt_us.count()), json_number(rtt_us.percentile(0.5)).c_str(),
              json_number(rtt_us.percentile(0.99)).c_str(), json_number(rtt_us.percentile(0.5) / 2).c_str());
  return 0;
}
