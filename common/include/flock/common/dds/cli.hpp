#pragma once
// Flags every DDS process shares (--config, --domain, --swarm, --dds-profile, --dds-profiles-file,
// --ros2-names, --log-level, --preset) and the start-up that goes with them. A --config file holds the same
// flags as "name = value" lines (CLI11 INI/TOML); flags given on the command line override it.

#include "flock/common/app/cli.hpp"
#include "flock/common/dds/participant.hpp"

#include <CLI/CLI.hpp>

#include <expected>
#include <optional>
#include <string>

namespace flock::dds {

struct CommonOptions {
  int domain_id = 0;
  std::string swarm = "flock";
  std::string profile = "loopback";
  std::string profiles_file;
  std::string log_level = "info";
  std::string preset = "paper-tuned";
  std::string scenario;        ///< config/scenarios NAME or .conf on top of the preset; empty: the preset's own
  bool ros2_names = false;     ///< ROS 2 topic and type names (names.hpp); `ros2-names = true` in a --config file
  int drop_data_percent = 0;   ///< fault injection (tests): see ParticipantOptions
  double state_delay_s = 0.0;  ///< fault injection (tests): see ParticipantOptions
};

void add_common_options(CLI::App& app, CommonOptions& options);

/// Applies the log level; returns the participant options for `node_name`.
std::expected<ParticipantOptions, std::string> apply_common_options(const CommonOptions& options,
                                                                    const std::string& node_name);

}  // namespace flock::dds
