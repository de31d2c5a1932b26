// flock-sim: simulated vehicles on DDS (see sim_node.hpp), or behind an emulated lab (--emulate-lab,
// see lab_node.hpp).
#include "lab_node.hpp"
#include "sim_node.hpp"

#include "flock/common/dds/cli.hpp"
#include "flock/common/exit_code.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"flock-sim: N simulated vehicles; publishes poses, applies velocity commands"};
  flock::dds::CommonOptions common;
  flock::simnode::SimOptions options;
  std::vector<std::string> drops;
  flock::dds::add_common_options(app, common);
  app.add_option("--vehicles", options.vehicles, "Number of vehicles, leader included (id 1)")->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of the start positions and model noise")->capture_default_str();
  app.add_option("--pose-rate-hz", options.pose_rate_hz, "Pose rate (0: one per control period)")
      ->check(flock::app::finite_in(0.0, 1000.0));
  app.add_option("--drop-pose", drops, "Fault injection ID@T: stop ID's poses T s after START");
  app.add_option("--land-after-no-command-s", options.land_after_no_command_s,
                 "A vehicle whose commands stopped this long lands")
      ->capture_default_str()->check(flock::app::finite_in(0.1, 60.0));
  app.add_option("--status-file", options.status_file, "Write a JSON status report here");
  flock::simnode::LabOptions lab;
  flock::simnode::add_lab_options(app, lab);
  if (auto rc = flock::app::parse_command_line(app, argc, argv)) return *rc;
  flock::app::StopSignal stop;  // before the node: it outlives the node's callbacks
  flock::app::install_stop_handlers(stop);  // before any thread

  for (const auto& d : drops) {
    auto drop = flock::simnode::parse_drop_pose(d);
    if (!drop) return std::fprintf(stderr, "%s\n", drop.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
    options.drop_pose_after_start_s[drop->first] = drop->second;
  }
  auto dds = flock::dds::apply_common_options(common, "flock-sim", flock::dds::RecoveryRank::kSource);
  if (!dds) return std::fprintf(stderr, "%s\n", dds.error().c_str()), flock::to_int(flock::ExitCode::kBadInput);
  auto preset = flock::dds::load_preset(common);
  if (!preset) return std::fprintf(stderr, "%s\n", preset.error().message.c_str()), flock::to_int(flock::ExitCode::kBadInput);
  if (lab.enabled) {
    auto lab_node = flock::simnode::LabNode::create(*preset, options.vehicles, options.seed, options.physics_period_s,
                                                    options.status_file, lab);
    if (!lab_node) return flock::app::make_logger("sim")->error("cannot start the lab: {}", lab_node.error()), flock::to_int(flock::ExitCode::kFailure);
    return (*lab_node)->run(stop);
  }
  auto node = flock::simnode::SimNode::create(*dds, *preset, options);
  if (!node) return flock::app::make_logger("sim")->error("cannot start: {}", node.error()), flock::to_int(flock::ExitCode::kFailure);
  return (*node)->run(stop);
}
