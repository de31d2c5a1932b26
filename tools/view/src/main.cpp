// flock-view: a live view of the swarm in the browser, and a Foxglove WebSocket server (see
// ws/ws_server.hpp, view_node.hpp and docs/view.md). Read-only.
#include <flock/common/config.hpp>

#include "flock/common/app/clock.hpp"
#include "flock/common/app/run_shell.hpp"
#include "flock/common/data_dir.hpp"
#include "flock/common/dds/cli.hpp"
#include "flock/common/exit_code.hpp"
#include "flock/view/view_node.hpp"
#include "flock/view/frames.hpp"
#include "ws_server.hpp"

#include <CLI/CLI.hpp>

#include <fstream>
#include <sstream>

namespace flock::view {
namespace {

int run(int argc, char** argv) {
  CLI::App app{"flock-view: a live view of the swarm at http://127.0.0.1:8765/ (and Foxglove at ws://…:8765)"};
  dds::CommonOptions common;
  flock_ws::Options server;
  double rate_hz = 15.0;
  dds::add_common_options(app, common);
  app.add_option("--bind", server.bind_address, "Address to serve on (loopback by default; 0.0.0.0 for every interface)")
      ->capture_default_str();
  app.add_option("--port", server.port, "TCP port of the page and the WebSocket")->capture_default_str()->check(CLI::Range(1, 65535));
  app.add_option("--rate-hz", rate_hz, "Updates pushed per second")->capture_default_str()->check(app::finite_in(1.0, 30.0));
  std::size_t client_buffer_kib = server.max_buffered_bytes / 1024;
  app.add_option("--client-buffer-kib", client_buffer_kib,
                 "Unsent KiB per client above which its newest frame waits (older waiting frames are dropped)")
      ->capture_default_str()->check(CLI::Range(1, 65536));
  if (auto rc = app::parse_command_line(app, argc, argv)) return *rc;
  server.max_buffered_bytes = client_buffer_kib * 1024;
  app::StopSignal stop;
  app::install_stop_handlers(stop);

  auto participant = dds::apply_common_options(common, "flock-view", flock::dds::RecoveryRank::kTool);
  if (!participant) return std::fprintf(stderr, "%s\n", participant.error().c_str()), to_int(ExitCode::kBadInput);
  auto log = app::make_logger("view");
  auto preset = dds::load_preset(common);
  if (!preset) return log->error("{}", preset.error().message), to_int(ExitCode::kBadInput);
  const std::string page_path = common::data_path("view/index.html", "FLOCK_VIEW_PAGE");
  std::ifstream page(page_path);
  if (!page) return log->error("cannot read the page {}", page_path), to_int(ExitCode::kFailure);
  std::stringstream text;
  text << page.rdbuf();
  server.page_html = text.str();
  server.hello_json = view::hello_json(*preset).dump();

  auto node = ViewNode::create(*participant, *preset);
  if (!node) return log->error("cannot start: {}", node.error().message), dds::exit_code(node.error().code);
  std::string error;
  auto web = flock_ws::Server::start(server, error);
  if (!web) return log->error("{}", error), to_int(ExitCode::kFailure);
  log->info("serving the swarm '{}' (domain {}) at http://{}:{}/ (Foxglove: ws://{}:{})", common.swarm, common.domain_id,
            server.bind_address, server.port, server.bind_address, server.port);
  const double t0 = app::mono_now_s();
  double next = t0;
  double next_log = t0 + 10.0;
  while (!stop.stopped()) {
    const double now = app::mono_now_s();
    if (now >= next) {
      const view::Snapshot snap = (*node)->snapshot(now, app::wall_now_ns(), now - t0);
      common::Json frame = view::frame_json(snap);
      flock_ws::Update u;
      u.vehicles = frame["vehicles"].dump();
      u.frame = frame.dump();
      u.scene = view::scene_update_json(snap).dump();
      u.metrics = view::metrics_json(snap).dump();
      u.stamp_ns = static_cast<std::uint64_t>(std::max<std::int64_t>(snap.stamp_ns, 0));
      web->publish(std::move(u));
      next += 1.0 / rate_hz;
      if (next < now) next = now + 1.0 / rate_hz;
    }
    if (now >= next_log) {
      const auto s = web->stats();
      log->info("{} client(s) so far ({} Foxglove), {} frames sent, {} dropped (slow clients)", s.clients,
                s.foxglove_clients, s.frames_sent, s.frames_dropped);
      next_log = now + 10.0;
    }
    stop.wait_for(std::chrono::duration<double>(std::max(0.0, next - app::mono_now_s())));
  }
  log->info("stopped");
  return 0;
}

}  // namespace
}  // namespace flock::view

int main(int argc, char** argv) { return flock::view::run(argc, argv); }
