// flock-mocap-bridge: OptiTrack Motive (NatNet) -> DDS pose samples (see mocap_bridge_node.hpp).
#include <flock/common/config.hpp>

#include "mocap_bridge_node.hpp"

#include "flock/common/dds/cli.hpp"
#include "flock/common/exit_code.hpp"
#include "flock/common/app/logging.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{"flock-mocap-bridge: NatNet rigid bodies -> ENU pose samples"};
  flock::dds::CommonOptions common;
  flock::mocap::MocapBridgeOptions options;
  auto& n = options.natnet;
  std::vector<std::string> bodies;
  std::string up_axis = "y";
  std::string version;
  flock::dds::add_common_options(app, common);
  app.add_option("--server-ip", n.server_ip, "Motive host address")->capture_default_str();
  app.add_option("--local-ip", n.local_ip, "Local interface address for sockets and the multicast join")
      ->capture_default_str();
  app.add_option("--multicast-group", n.multicast_group, "NatNet multicast group")->capture_default_str();
  app.add_option("--data-port", n.data_port, "NatNet data port (multicast)")->capture_default_str();
  app.add_option("--command-port", n.command_port, "NatNet command port on the server")->capture_default_str();
  app.add_flag("--unicast", n.unicast, "Unicast mode: CONNECT, then frames to the command socket, KEEPALIVE");
  app.add_option("--body", bodies, "RIGID_BODY_ID:VEHICLE_ID, repeatable (e.g. --body 2:3)")->required();
  app.add_option("--up-axis", up_axis, "Motive's up axis: y (default) or z")->capture_default_str();
  app.add_option("--natnet-version", version, "Parse frames as this version (e.g. 4.1) instead of SERVERINFO's");
  app.add_option("--mocap-rate-hz", options.mocap_rate_hz, "Motive frame rate; pose deadline = 3 periods")
      ->capture_default_str()->check(flock::app::finite_in(1.0, 1000.0));
  auto& t = options.tracking;
  app.add_option("--position-noise-m", t.estimator.position_noise_m,
                 "Motive's position noise (1 sigma); sets the velocity filter's gains")
      ->capture_default_str()->check(flock::app::finite_in(1e-6, 0.1));
  app.add_option("--acceleration-psd", t.estimator.acceleration_psd_m2ps3,
                 "Velocity filter's process noise (white acceleration, m^2/s^3): lower is smoother and lags more")
      ->capture_default_str()->check(flock::app::finite_in(1e-6, 10.0));
  app.add_option("--manoeuvre-nis-ratio", t.estimator.manoeuvre_nis_ratio,
                 "Velocity filter: innovations this many times their long-run level are a manoeuvre, "
                 "followed with faster gains (0: off, fixed gains; else > 1)")
      ->capture_default_str()->check(flock::app::finite_in(0.0, 100.0));
  app.add_option("--max-body-speed-mps", t.estimator.max_speed_mps,
                 "Velocity estimates are clamped to this; the jump gate allows this speed")
      ->capture_default_str()->check(flock::app::finite_in(0.1, 50.0));
  app.add_option("--jump-gate-m", t.jump_gate_m,
                 "A pose this far (plus max speed x dt) from its track is refused: body untracked")
      ->capture_default_str()->check(flock::app::finite_in(0.001, 10.0));
  app.add_option("--frozen-body-s", t.frozen_body_s,
                 "A body whose pose stays bit-identical this long is untracked (0: off)")
      ->capture_default_str()->check(flock::app::finite_in(0.0, 10.0));
  app.add_option("--track-reinit-s", t.estimator.reinit_after_s,
                 "A body without an accepted pose this long starts a new track")
      ->capture_default_str()->check(flock::app::finite_in(0.01, 60.0));
  if (auto rc = flock::app::parse_command_line(app, argc, argv)) return *rc;
  flock::app::StopSignal stop;  // before the node: it outlives the node's callbacks
  flock::app::install_stop_handlers(stop);  // before any thread

  for (const auto& b : bodies) {
    auto mapping = flock::natnet::parse_body_mapping(b);
    if (!mapping) return std::fprintf(stderr, "%s\n", mapping.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
    if (auto added = options.bodies.add(*mapping); !added) return std::fprintf(stderr, "%s\n", added.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
  }
  auto axis = flock::natnet::parse_up_axis(up_axis);
  if (!axis) return std::fprintf(stderr, "%s\n", axis.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
  options.up_axis = *axis;
  if (!version.empty()) {
    auto v = flock::natnet::parse_version(version);
    if (!v) return std::fprintf(stderr, "%s\n", v.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
    n.version_override = *v;
  }
  auto dds = flock::dds::apply_common_options(common, "flock-mocap-bridge", flock::dds::RecoveryRank::kSource);
  if (!dds) return std::fprintf(stderr, "%s\n", dds.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
  // The preset's [dds] keys place the poses in spatial partitions, as the agents read them.
  auto preset = flock::dds::load_preset(common);
  if (!preset) return std::fprintf(stderr, "%s\n", preset.error().message.c_str()), flock::to_int(flock::ExitCode::kBadInput);
  options.cells = preset->cells;
  auto node = flock::mocap::MocapBridgeNode::create(*dds, std::move(options));
  if (!node) return flock::app::make_logger("mocap_bridge")->error("cannot start: {}", node.error()), flock::to_int(flock::ExitCode::kFailure);
  return (*node)->run(stop);
}
