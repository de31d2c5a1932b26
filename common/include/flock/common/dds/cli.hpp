#pragma once
// Flags every DDS process shares (--config, --domain, --swarm, --dds-profile, --dds-profiles-file,
// --ros2-names, --log-level, --preset, --scenario, --set, --security, --require-security) and the
// start-up that goes with them. A --config file holds the same
// flags as "name = value" lines (CLI11 INI/TOML); flags given on the command line override it.

#include "flock/common/app/cli.hpp"
#include "flock/common/dds/participant.hpp"

#include <CLI/CLI.hpp>

#include <expected>
#include <optional>
#include <string>
#include <vector>

namespace flock::config {
struct Preset;  // config.hpp (included by the callers of load_preset: Eigen must come before Fast DDS's headers)
struct ConfigError;
}  // namespace flock::config

namespace flock::dds {

struct CommonOptions {
  int domain_id = 0;
  std::string swarm = "flock";
  std::string profile = "loopback";
  std::string profiles_file;
  std::string log_level = "info";
  std::string preset = "paper-tuned";
  std::string scenario;        ///< config/scenarios NAME or .conf on top of the preset; empty: the preset's own
  std::vector<std::string> sets;  ///< --set section.key=value overrides, applied last (as flock-experiment's)
  bool ros2_names = false;     ///< ROS 2 topic and type names (names.hpp); `ros2-names = true` in a --config file
  int drop_data_percent = 0;   ///< fault injection (tests): see ParticipantOptions
  double state_delay_s = 0.0;  ///< fault injection (tests): see ParticipantOptions
  std::string security_enclave;  ///< --security DIR/enclaves/NAME or $FLOCK_SECURITY_ENCLAVE; empty: no security
  bool require_security = false;  ///< --require-security: refuse to start without an enclave
  double handshake_stall_s = 10.0;  ///< see ParticipantOptions
  std::string stall_handshake_with;  ///< fault injection (tests): see ParticipantOptions
  bool stall_handshake_once = false;  ///< fault injection (tests): see ParticipantOptions
};

void add_common_options(CLI::App& app, CommonOptions& options);

/// The preset, its --scenario and the --set overrides, as every process of the swarm resolves them.
std::expected<config::Preset, config::ConfigError> load_preset(const CommonOptions& options);

/// Applies the log level; returns the participant options for `node_name` (its participant
/// name), of recovery rank `rank` (peer_health.hpp). Without an enclave while --require-security is
/// set, the error says so (the caller exits 2).
std::expected<ParticipantOptions, std::string> apply_common_options(const CommonOptions& options,
                                                                    const std::string& node_name, RecoveryRank rank);

}  // namespace flock::dds
