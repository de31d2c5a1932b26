#include "flock/common/dds/cli.hpp"

#include "flock/common/app/cli.hpp"
#include "flock/common/app/logging.hpp"

namespace flock::dds {

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.set_config("--config", "", "Config file of flag values (name = value); flags override it");
  app.add_option("--domain", o.domain_id, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  app.add_option("--swarm", o.swarm, "Swarm name (DDS partition)")->capture_default_str();
  app.add_option("--dds-profile", o.profile,
                 "Participant profile: loopback, lan_multicast, lan_unicast, discovery_client, "
                 "udp_only, udp_only_discovery_client")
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
  app.add_option("--dds-drop-data-percent", o.drop_data_percent,
                 "Fault injection: drop this % of the DDS data messages sent (needs a UDP-only profile)")
      ->check(CLI::Range(0, 100));
  app.add_option("--dds-state-delay-s", o.state_delay_s, "Fault injection: deliver every state sample this late")
      ->check(app::finite_in(0.0, 1.0));
}

std::expected<ParticipantOptions, std::string> apply_common_options(const CommonOptions& o,
                                                                    const std::string& node_name) {
  if (auto lvl = app::set_log_level(o.log_level); !lvl) return std::unexpected(lvl.error());
  if (auto named = check_swarm_name(Naming{o.ros2_names, o.swarm}); !named) return std::unexpected(named.error());
  ParticipantOptions p;
  p.domain_id = o.domain_id;
  p.swarm = o.swarm;
  p.profile = o.profile;
  p.profiles_file = o.profiles_file;
  p.node_name = node_name;
  p.ros2_names = o.ros2_names;
  p.drop_data_percent = o.drop_data_percent;
  p.state_delay_s = o.state_delay_s;
  return p;
}

}  // namespace flock::dds
