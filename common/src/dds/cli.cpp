#include <flock/common/config.hpp>

#include "flock/common/dds/cli.hpp"

#include "flock/common/app/cli.hpp"
#include "flock/common/app/logging.hpp"

namespace flock::dds {

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.set_config("--config", "", "Config file of flag values (name = value); flags override it");
  app.add_option("--domain", o.domain_id, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  app.add_option("--swarm", o.swarm, "Swarm name (DDS partition)")->capture_default_str();
  app.add_option("--dds-profile", o.profile,
                 "Participant profile: loopback, shm (one host, Fast DDS only: shared memory, no UDP), "
                 "loopback_discovery_client, lan_multicast, lan_unicast, discovery_client, udp_only, "
                 "udp_only_discovery_client")
      ->capture_default_str();
  app.add_option("--dds-profiles-file", o.profiles_file,
                 "Fast DDS XML profiles file (default: $FLOCK_DDS_PROFILES or config/dds/flock_profiles.xml)");
  app.add_flag("--ros2-names", o.ros2_names,
               "ROS 2 names: topics rt/<swarm>/<topic>, types flock_msgs::msg::dds_::<Type>_, no partition "
               "(every process of a swarm must agree; docs/interop.md)");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  app.add_option("--preset", o.preset, "Preset name or .conf path (config/presets)")->capture_default_str();
  app.add_option("--scenario", o.scenario,
                 "Scenario name or .conf path (config/scenarios) on top of the preset, as flock-experiment's "
                 "--scenario (default: the preset's own scenario and path)");
  app.add_option("--set", o.sets,
                 "Override a preset key, section.key=value (repeatable; applied after --preset and --scenario; "
                 "every process of one swarm needs the same)");
  app.add_option("--dds-drop-data-percent", o.drop_data_percent,
                 "Fault injection: drop this % of the DDS data messages sent (needs a UDP-only profile)")
      ->check(CLI::Range(0, 100));
  app.add_option("--dds-state-delay-s", o.state_delay_s, "Fault injection: deliver every state sample this late")
      ->check(app::finite_in(0.0, 1.0));
  app.add_option("--security", o.security_enclave,
                 "DDS-Security enclave DIR/enclaves/NAME (scripts/keystore.sh; docs/security.md); default "
                 "$FLOCK_SECURITY_ENCLAVE, none: no security")
      ->envname("FLOCK_SECURITY_ENCLAVE");
  app.add_flag("--require-security", o.require_security,
               "Refuse to start without a --security enclave (also $FLOCK_REQUIRE_SECURITY=1, or "
               "require-security = true in a --config file)")
      ->envname("FLOCK_REQUIRE_SECURITY");
  app.add_option("--handshake-stall-s", o.handshake_stall_s,
                 "With --security: a peer still not authenticated this long after its discovery is logged, and "
                 "the stalled handshake healed by re-creating a participant (docs/security.md)")
      ->capture_default_str()
      ->check(app::finite_in(1.0, 600.0));
  app.add_option("--dds-stall-handshake-with", o.stall_handshake_with,
                 "Fault injection: drop every DDS-Security handshake message this process sends to the participant "
                 "named NAME (e.g. flock-agent-3), so that the pair never authenticates (needs a UDP-only profile)");
  app.add_flag("--dds-stall-handshake-once", o.stall_handshake_once,
               "Fault injection: with --dds-stall-handshake-with, only this process's first participant drops them "
               "(a re-created one heals the pair)");
}

std::expected<config::Preset, config::ConfigError> load_preset(const CommonOptions& o) {
  config::ConfigTable overrides;
  for (const auto& s : o.sets)
    if (auto ok = config::add_override(overrides, s); !ok) return std::unexpected(ok.error());
  return config::load_preset(o.preset, o.scenario, overrides);
}

std::expected<ParticipantOptions, std::string> apply_common_options(const CommonOptions& o,
                                                                    const std::string& node_name, RecoveryRank rank) {
  if (auto lvl = app::set_log_level(o.log_level); !lvl) return std::unexpected(lvl.error());
  if (auto named = check_swarm_name(Naming{o.ros2_names, o.swarm}); !named) return std::unexpected(named.error());
  if (o.require_security && o.security_enclave.empty()) {
    return std::unexpected(node_name + ": --require-security is set but no enclave is given: pass --security "
                                       "DIR/enclaves/NAME or set FLOCK_SECURITY_ENCLAVE (make one with "
                                       "scripts/keystore.sh; docs/security.md)");
  }
  ParticipantOptions p;
  p.domain_id = o.domain_id;
  p.swarm = o.swarm;
  p.profile = o.profile;
  p.profiles_file = o.profiles_file;
  p.node_name = node_name;
  p.ros2_names = o.ros2_names;
  p.drop_data_percent = o.drop_data_percent;
  p.state_delay_s = o.state_delay_s;
  p.security_enclave = o.security_enclave;
  p.recovery_rank = rank;
  p.handshake_stall_s = o.handshake_stall_s;
  p.stall_handshake_with = o.stall_handshake_with;
  p.stall_handshake_once = o.stall_handshake_once;
  if (o.stall_handshake_once && o.stall_handshake_with.empty())
    return std::unexpected(node_name + ": --dds-stall-handshake-once needs --dds-stall-handshake-with NAME");
  return p;
}

}  // namespace flock::dds
