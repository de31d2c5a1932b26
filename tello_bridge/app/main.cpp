// flock-tello-bridge: DDS velocity/mission commands -> one or several Tellos (see tello_bridge_node.hpp).
#include "tello_bridge_node.hpp"

#include "flock/common/dds/cli.hpp"
#include "flock/common/exit_code.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{"flock-tello-bridge: velocity commands -> Tello SDK rc, Tello state -> vehicle status"};
  flock::dds::CommonOptions common;
  flock::tellonode::TelloBridgeOptions options;
  auto& d = options.driver;
  auto& link = d.link;
  std::vector<std::string> drones;
  flock::dds::add_common_options(app, common);
  app.add_option("--drone", drones, "VEHICLE_ID=IP[:PORT], repeatable (e.g. --drone 2=192.168.10.1)")->required();
  app.add_option("--tello-port", d.tello_port, "Tello command port")->capture_default_str();
  app.add_option("--state-port", d.state_port, "Local port of the Tello state stream")->capture_default_str();
  app.add_option("--local-ip", d.local_ip, "Local address for both sockets")->capture_default_str();
  app.add_option("--speed-cm-s", link.speed_cm_s, "Speed scale sent with `speed` (rc 100 = this)")
      ->capture_default_str()->check(CLI::Range(10, 100));
  app.add_option("--yaw-full-scale-deg-s", d.yaw_full_scale_deg_s, "Yaw rate at rc d = 100")
      ->capture_default_str()->check(flock::app::finite_in(1.0, 1000.0));
  app.add_option("--hover-after-s", link.hover_after_s, "No velocity command this long: rc 0 0 0 0 (default: preset)")
      ->check(flock::app::finite_in(0.01, 60.0));
  app.add_option("--land-after-s", link.land_after_s, "No velocity command this long: land")
      ->capture_default_str()->check(flock::app::finite_in(0.01, 60.0));
  app.add_option("--rc-resend-s", link.rc_resend_period_s, "Re-send the current rc this often (< 15 s)")
      ->capture_default_str()->check(flock::app::finite_in(0.02, 10.0));
  app.add_option("--pose-timeout-s", options.pose_timeout_s, "Yaw older than this: hover")
      ->capture_default_str()->check(flock::app::finite_in(0.01, 10.0));
  if (auto rc = flock::app::parse_command_line(app, argc, argv)) return *rc;
  flock::app::StopSignal stop;  // before the node: it outlives the node's callbacks
  flock::app::install_stop_handlers(stop);  // before any thread

  for (const auto& text : drones) {
    auto drone = flock::tello::parse_drone_mapping(text);
    if (!drone) return std::fprintf(stderr, "%s\n", drone.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
    d.drones.push_back(*drone);
  }
  auto dds = flock::dds::apply_common_options(common, "flock-tello-bridge", flock::dds::RecoveryRank::kSource);
  if (!dds) return std::fprintf(stderr, "%s\n", dds.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
  auto preset = flock::dds::load_preset(common);
  if (!preset) return std::fprintf(stderr, "%s\n", preset.error().message.c_str()), flock::to_int(flock::ExitCode::kBadInput);
  if (app.count("--hover-after-s") == 0) link.hover_after_s = preset->failsafe.command_timeout_s;
  if (!(link.land_after_s > link.hover_after_s))
    return std::fprintf(stderr, "--land-after-s %g must be greater than --hover-after-s %g\n", link.land_after_s,
                        link.hover_after_s), flock::to_int(flock::ExitCode::kBadInput);
  auto node = flock::tellonode::TelloBridgeNode::create(*dds, *preset, std::move(options));
  if (!node) return flock::app::make_logger("tello_bridge")->error("cannot start: {}", node.error()), flock::to_int(flock::ExitCode::kFailure);
  return (*node)->run(stop);
}
