// flock-leader: the swarm's leader. It follows the preset's reference path (core::make_path) and
// publishes its state (role LEADER) and its velocity command, with the same failsafes as an agent
// except that it has no leader to lose (see agent/agent_node.hpp).
#include "flock/agent/agent_node.hpp"
#include "flock/common/dds/cli.hpp"
#include "flock/common/exit_code.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"flock-leader: follows the preset's path and publishes as a vehicle"};
  flock::dds::CommonOptions common;
  flock::agent::AgentOptions options;
  options.id = 1;
  options.leader = true;
  flock::dds::add_common_options(app, common);
  app.add_option("--id", options.id, "Vehicle id of the leader")->capture_default_str()->check(CLI::Range(1, 254));
  app.add_flag("--autostart", options.autostart, "Start the path without waiting for a START mission");
  app.add_option("--id-check-s", options.id_check_s, "Listen this long for a duplicate id before starting")
      ->capture_default_str()->check(flock::dds::finite_in(0.0, 60.0));
  app.add_option("--status-file", options.status_file, "Write a JSON status report here");
  if (auto rc = flock::dds::parse_command_line(app, argc, argv)) return *rc;
  flock::dds::StopSignal stop;  // before the node: it outlives the node's callbacks
  flock::dds::install_stop_handlers(stop);  // before any thread

  auto dds = flock::dds::apply_common_options(common, "flock-leader");
  if (!dds) return std::fprintf(stderr, "%s\n", dds.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
  auto log = flock::dds::make_logger("leader." + std::to_string(options.id));
  auto preset = flock::config::load_preset(common.preset, common.scenario);
  if (!preset) return log->error("{}", preset.error().message), flock::to_int(flock::ExitCode::kBadInput);
  auto node = flock::agent::AgentNode::create(*dds, *preset, options);
  if (!node) {
    log->error("cannot start: {}", node.error().message);
    return flock::dds::exit_code(node.error().code);
  }
  return (*node)->run(stop);
}
