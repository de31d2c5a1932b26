// flock-agent --id N: one follower of the swarm (see agent_node.hpp).
#include "flock/agent/agent_node.hpp"
#include "flock/common/dds/cli.hpp"
#include "flock/common/exit_code.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"flock-agent: one follower; runs the flocking controller on DDS samples"};
  flock::dds::CommonOptions common;
  flock::agent::AgentOptions options;
  flock::dds::add_common_options(app, common);
  app.add_option("--id", options.id, "Vehicle id (2..254; 1 is the leader)")->required()->check(CLI::Range(1, 254));
  app.add_option("--controller", options.controller, "mrf or vasarhelyi (default: the preset's)");
  app.add_flag("--autostart", options.autostart, "Start flocking without waiting for a START mission");
  app.add_option("--id-check-s", options.id_check_s, "Listen this long for a duplicate id before starting")
      ->capture_default_str()->check(flock::dds::finite_in(0.0, 60.0));
  app.add_option("--status-file", options.status_file, "Write a JSON status report here");
  if (auto rc = flock::dds::parse_command_line(app, argc, argv)) return *rc;
  flock::dds::StopSignal stop;  // before the node: it outlives the node's callbacks
  flock::dds::install_stop_handlers(stop);  // before any thread

  auto dds = flock::dds::apply_common_options(common, "flock-agent-" + std::to_string(options.id));
  if (!dds) return std::fprintf(stderr, "%s\n", dds.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
  auto log = flock::dds::make_logger("agent." + std::to_string(options.id));
  auto preset = flock::config::load_preset(common.preset, common.scenario);
  if (!preset) return log->error("{}", preset.error().message), flock::to_int(flock::ExitCode::kBadInput);
  auto node = flock::agent::AgentNode::create(*dds, *preset, options);
  if (!node) {
    log->error("cannot start: {}", node.error().message);
    return flock::dds::exit_code(node.error().code);
  }
  return (*node)->run(stop);
}
