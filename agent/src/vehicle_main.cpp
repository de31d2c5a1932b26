#include "flock/agent/vehicle_main.hpp"

#include "flock/agent/vehicle_node.hpp"
#include "flock/common/dds/cli.hpp"
#include "flock/common/dds/spatial.hpp"
#include "flock/common/exit_code.hpp"

#include <flock/common/flight_setup.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>

namespace flock::agent {

int vehicle_main(int argc, char** argv, core::Role role) {
  const bool leader = role == core::Role::kLeader;
  CLI::App app{leader ? "flock-leader: follows the preset's path and publishes as a vehicle"
                      : "flock-agent: one follower; runs the flocking controller on DDS samples"};
  dds::CommonOptions common;
  VehicleOptions options;
  std::string controller;
  dds::add_common_options(app, common);
  if (leader) {
    options.id = 1;
    app.add_option("--id", options.id, "Vehicle id of the leader")->capture_default_str()->check(CLI::Range(1, 254));
    app.add_flag("--autostart", options.autostart, "Start the path without waiting for a START mission");
  } else {
    app.add_option("--id", options.id, "Vehicle id (2..254; 1 is the leader)")->required()->check(CLI::Range(1, 254));
    app.add_option("--controller", controller, "mrf or vasarhelyi (default: the preset's)");
    app.add_flag("--autostart", options.autostart, "Start flocking without waiting for a START mission");
  }
  app.add_option("--id-check-s", options.id_check_s, "Listen this long for a duplicate id before starting")
      ->capture_default_str()->check(app::finite_in(0.0, 60.0));
  app.add_option("--status-file", options.status_file, "Write a JSON status report here");
  if (auto rc = app::parse_command_line(app, argc, argv)) return *rc;
  app::StopSignal stop;             // before the node: it outlives the node's callbacks
  app::install_stop_handlers(stop);  // before any thread

  auto participant = dds::apply_common_options(
      common, leader ? std::string("flock-leader") : "flock-agent-" + std::to_string(options.id),
      dds::RecoveryRank::kVehicle);
  if (!participant) return std::fprintf(stderr, "%s\n", participant.error().c_str()), to_int(ExitCode::kBadInput);
  auto log = app::make_logger(std::string(node_name(role)) + "." + std::to_string(options.id));
  auto preset = dds::load_preset(common);
  if (!preset) return log->error("{}", preset.error().message), to_int(ExitCode::kBadInput);
  // Spatial partitions: what a vehicle reads is certain only within the guaranteed radius, so its
  // sensing radius is capped there (dds/spatial.hpp; docs/swarm.md "Spatial partitions").
  preset->mrf.sensing_radius_m =
      dds::capped_sensing_radius_m(preset->cells, participant->naming(), preset->mrf.sensing_radius_m);
  auto guidance = leader ? config::make_leader_guidance(*preset) : config::make_follower_guidance(*preset, controller);
  if (!guidance) return log->error("{}", guidance.error()), to_int(ExitCode::kBadInput);
  auto node = VehicleNode::create(*participant, *preset, options, std::move(*guidance));
  if (!node) {
    log->error("cannot start: {}", node.error().message);
    return dds::exit_code(node.error().code);
  }
  return (*node)->run(stop);
}

}  // namespace flock::agent
