#pragma once
// Config files and presets. A config file is INI-like text:
//   # comment
//   [section]
//   key = value
// Keys are addressed as "section.key". Parsing is strict: a malformed line, a duplicate key,
// an unknown key or a bad value is an error that names the file, line, key and value.
// A preset (config/presets/NAME.conf) fills every parameter struct of the system; values not
// given keep the struct defaults (the paper's simulation column).

#include "flock/core/leader_path.hpp"
#include "flock/core/mrf_params.hpp"
#include "flock/core/olfati_saber.hpp"
#include "flock/core/spatial_cells.hpp"
#include "flock/core/vasarhelyi.hpp"
#include "flock/core/vehicle_params.hpp"

#include <expected>
#include <map>
#include <string>
#include <string_view>

namespace flock::config {

struct ConfigError {
  std::string message;  ///< complete, user-facing: names the file/line/key/value at fault
};

/// Config and waypoint files larger than this are refused (a config is a few kB).
inline constexpr std::size_t kMaxFileBytes = 1 << 20;
/// scenario.vehicles must lie in [1, kMaxVehicles]: the batch runner's 10 000-vehicle swarms (a
/// process per vehicle, flock-swarm, has its own, lower cap).
inline constexpr int kMaxVehicles = 10000;
/// scenario.altitude_m must lie in [kMinAltitudeM, kMaxAltitudeM]: above the floor, below a lab ceiling.
inline constexpr double kMinAltitudeM = 0.2;
inline constexpr double kMaxAltitudeM = 10.0;

struct ConfigEntry {
  std::string value;
  int line = 0;  ///< 1-based; -1 for a --set override
};
using ConfigTable = std::map<std::string, ConfigEntry, std::less<>>;

/// Parse config text. `origin` (a file name) prefixes error messages.
std::expected<ConfigTable, ConfigError> parse_config_text(std::string_view text,
                                                          std::string_view origin = "<text>");
std::expected<ConfigTable, ConfigError> read_config_file(const std::string& path);

/// Failsafe timing used by the agent's mode machine (architecture.md "Failsafes").
struct FailsafeParams {
  double pose_timeout_s = 0.1;       ///< no own pose for this long: hover (zero velocity)
  double land_after_s = 0.5;         ///< still no pose this long after the hover began: land
  double leader_timeout_s = 0.3;     ///< no leader state this long: hold
  double neighbour_timeout_s = 0.15; ///< a neighbour's state older than this is dropped
  double command_timeout_s = 0.25;   ///< sim/bridge: no velocity command this long: hover
  // Link degradation: the fraction of the other vehicles' state samples lost (gaps in their
  // control_seq) over the last link_window_s. 7 vehicles, 40 s: 10 % DDS data loss peaks at 0.14..0.19
  // per vehicle, 30 % at 0.36..0.42.
  double link_window_s = 1.5;               ///< sliding window of the loss estimate
  double link_hold_loss_fraction = 0.25;    ///< more lost than this: HOLD (link-degraded)
  double link_resume_loss_fraction = 0.15;  ///< HOLD (link-degraded) resumes at or below this
  double link_land_after_s = 3.0;           ///< still degraded this long after the hold began: land
  /// A pose lost because this process re-created its DDS participant (a stalled secure handshake,
  /// docs/security.md): hover up to this long for discovery and authentication to bring it back,
  /// instead of land_after_s.
  double reconnect_hold_s = 5.0;
};

struct ScenarioParams {
  std::string name = "paper-sim";
  int vehicles = 7;                    ///< including the leader (id 1)
  double duration_s = 120.0;
  double init_box_m = 3.0;             ///< followers start uniformly in a square this wide (at least)
  /// init_box_scaling = grow (false): the box widens to fit `vehicles` at the spacing when it is too
  /// small (start_box_m); fixed (true): it stays, and too many vehicles for it are an error.
  bool init_box_fixed = false;
  double init_min_spacing_m = 1.0;     ///< minimum start distance between any two vehicles
  double altitude_m = 1.0;             ///< 2-D runs fly at this fixed height
  core::PathParams path;
};

struct Preset {
  std::string name;
  std::string controller = "mrf";      ///< default controller: mrf | vasarhelyi | olfati-saber
  core::MrfParams mrf;
  core::VasarhelyiParams vasarhelyi;
  core::OlfatiSaberParams olfati;
  core::VehicleModelParams vehicle;
  ScenarioParams scenario;
  FailsafeParams failsafe;
  /// [dds] cell_size_m, cell_hysteresis_m: spatial DDS partitions (docs/swarm.md "Spatial
  /// partitions"); on by default with 10 m cells, cell_size_m = 0 turns them off.
  core::CellParams cells;
};

/// Directory holding the shipped presets: $FLOCK_PRESET_DIR, else the source tree's config/presets.
std::string preset_dir();

/// `name_or_path`: a preset name (paper-literal, paper-tuned, experiment, …) or a path to a .conf.
/// Unknown names list the available presets in the error.
std::expected<Preset, ConfigError> load_preset(const std::string& name_or_path);
/// The preset, then the scenario file config/scenarios/SCENARIO.conf (or a path) on top of it; a
/// scenario file may only set scenario.* and path.* keys. Empty `scenario`: the preset's own.
/// `overrides` ("section.key" → value, e.g. from --set flags) are applied last.
std::expected<Preset, ConfigError> load_preset(const std::string& name_or_path, const std::string& scenario,
                                               const ConfigTable& overrides = {});

/// The value of `key` ("section.key", as a preset file spells it) in `preset`, printed as a preset
/// file would set it (numbers in their shortest exact form). An unknown key is an error listing
/// the known ones. (path.waypoints_file prints empty: the preset keeps the waypoints, not the file.)
std::expected<std::string, ConfigError> preset_value(const Preset& preset, std::string_view key);

/// Parses "section.key=value" (a --set flag) into `table`; the error names the bad text.
std::expected<void, ConfigError> add_override(ConfigTable& table, std::string_view assignment);

/// Directory holding the shipped scenarios: $FLOCK_SCENARIO_DIR, else config/scenarios.
std::string scenario_dir();

std::expected<Preset, ConfigError> preset_from_table(const ConfigTable& table, std::string name,
                                                     std::string_view origin);

}  // namespace flock::config
