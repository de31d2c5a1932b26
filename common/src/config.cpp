#include "flock/common/config.hpp"

#include "flock/common/data_dir.hpp"

#include "flock/common/number_parse.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>

namespace flock::config {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool valid_name(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

std::unexpected<ConfigError> fail(std::string_view origin, int line, const std::string& what) {
  std::ostringstream m;
  if (line < 0) m << "--set: " << what;
  else if (line == 0) m << origin << ": " << what;
  else m << origin << ":" << line << ": " << what;
  return std::unexpected(ConfigError{m.str()});
}

std::expected<double, std::string> to_double(const std::string& v) { return parse::finite_double(v, ""); }

std::expected<int, std::string> to_int(const std::string& v) {
  auto i = parse::integer_in(v, "", std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  if (!i) return std::unexpected(i.error());
  return static_cast<int>(*i);
}

/// One preset key: how to set its field from text, and how to print the field back.
struct Binding {
  std::function<std::expected<void, std::string>(const std::string&)> set;
  std::function<std::string()> get;
};

std::string shortest(double v) {
  char buf[64];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

Binding real(double& field) {
  return {[&field](const std::string& v) -> std::expected<void, std::string> {
            auto d = to_double(v);
            if (!d) return std::unexpected(d.error());
            field = *d;
            return {};
          },
          [&field] { return shortest(field); }};
}
Binding degrees(double& field_rad) {
  return {[&field_rad](const std::string& v) -> std::expected<void, std::string> {
            auto d = to_double(v);
            if (!d) return std::unexpected(d.error());
            field_rad = *d * std::numbers::pi / 180.0;
            return {};
          },
          [&field_rad] { return shortest(field_rad * 180.0 / std::numbers::pi); }};
}
Binding integer(int& field) {
  return {[&field](const std::string& v) -> std::expected<void, std::string> {
            auto d = to_int(v);
            if (!d) return std::unexpected(d.error());
            field = *d;
            return {};
          },
          [&field] { return std::to_string(field); }};
}
Binding choice(bool& field, std::string_view when_false, std::string_view when_true) {
  return {[&field, when_false, when_true](const std::string& v) -> std::expected<void, std::string> {
            if (v == when_false) field = false;
            else if (v == when_true) field = true;
            else return std::unexpected("'" + v + "' is not " + std::string(when_false) + " or " + std::string(when_true));
            return {};
          },
          [&field, when_false, when_true] { return std::string(field ? when_true : when_false); }};
}
Binding text(std::string& field) {
  return {[&field](const std::string& v) -> std::expected<void, std::string> {
            field = v;
            return {};
          },
          [&field] { return field; }};
}

std::expected<std::string, std::string> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected("cannot read '" + path + "'");
  std::string out(kMaxFileBytes + 1, '\0');
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  if (in.bad()) return std::unexpected("cannot read '" + path + "'");
  out.resize(static_cast<std::size_t>(in.gcount()));
  if (out.size() > kMaxFileBytes)
    return std::unexpected("'" + path + "' is larger than " + std::to_string(kMaxFileBytes) + " bytes");
  return out;
}

}  // namespace

std::expected<ConfigTable, ConfigError> parse_config_text(std::string_view text, std::string_view origin) {
  ConfigTable table;
  std::string section;
  int line_no = 0;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
    ++line_no;
    if (line.find('\0') != std::string_view::npos) return fail(origin, line_no, "NUL byte in config text");
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    if (line.front() == '[') {
      if (line.back() != ']') return fail(origin, line_no, "section header '" + std::string(line) + "' lacks ']'");
      const auto name = trim(line.substr(1, line.size() - 2));
      if (!valid_name(name)) return fail(origin, line_no, "bad section name '" + std::string(name) + "'");
      section = name;
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos)
      return fail(origin, line_no, "expected 'key = value', got '" + std::string(line) + "'");
    const auto key = trim(line.substr(0, eq));
    auto value = trim(line.substr(eq + 1));
    if (!valid_name(key)) return fail(origin, line_no, "bad key name '" + std::string(key) + "'");
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
    if (value.empty()) return fail(origin, line_no, "key '" + std::string(key) + "' has no value");
    const std::string full = section.empty() ? std::string(key) : section + "." + std::string(key);
    if (table.contains(full)) return fail(origin, line_no, "duplicate key '" + full + "'");
    table.emplace(full, ConfigEntry{std::string(value), line_no});
  }
  return table;
}

std::expected<ConfigTable, ConfigError> read_config_file(const std::string& path) {
  auto content = slurp(path);
  if (!content) return std::unexpected(ConfigError{"config file: " + content.error()});
  return parse_config_text(*content, path);
}

std::string preset_dir() {
  return common::data_path("presets", "FLOCK_PRESET_DIR");
}

/// Every key a preset may set, bound to its field in `p` (path.waypoints_file to `waypoints_file`).
std::map<std::string, Binding, std::less<>> bindings(Preset& p, std::string& waypoints_file) {
  auto& m = p.mrf;
  auto& v = p.vasarhelyi;
  auto& os = p.olfati;
  auto& veh = p.vehicle;
  auto& sc = p.scenario;
  auto& pa = sc.path;
  auto& fs = p.failsafe;
  return {
      {"preset.controller", text(p.controller)},
      {"mrf.dimension", integer(m.dimension)},
      {"mrf.k_neighbours", integer(m.k_neighbours)},
      {"mrf.neighbour_rule", choice(m.leader_within_k, "k-plus-leader", "leader-within-k")},
      {"mrf.sensing_radius_m", real(m.sensing_radius_m)},
      {"mrf.attraction_gain", real(m.attraction_gain)},
      {"mrf.repulsion_gain", real(m.repulsion_gain)},
      {"mrf.attraction_range_m", real(m.attraction_range_m)},
      {"mrf.repulsion_range_m", real(m.repulsion_range_m)},
      {"mrf.direction_count", integer(m.direction_count)},
      {"mrf.elevation_count", integer(m.elevation_count)},
      {"mrf.input_step_mps2", real(m.input_step_mps2)},
      {"mrf.max_input_mps2", real(m.max_input_mps2)},
      {"mrf.max_speed_mps", real(m.max_speed_mps)},
      {"mrf.horizon_s", real(m.horizon_s)},
      {"mrf.period_s", real(m.period_s)},
      {"mrf.command_lead_s", real(m.command_lead_s)},
      {"mrf.alignment_scale", real(m.alignment_scale)},
      {"mrf.input_scale", real(m.input_scale)},
      {"mrf.input_turn_scale_rad", real(m.input_turn_scale_rad)},
      {"mrf.velocity_scale_mps", real(m.velocity_scale_mps)},
      {"mrf.smoothing", real(m.smoothing)},
      {"mrf.collision_radius_m", real(m.collision_radius_m)},
      {"mrf.collision_penalty", real(m.collision_penalty)},
      {"mrf.convergence_epsilon", real(m.convergence_epsilon)},
      {"mrf.max_iterations", integer(m.max_iterations)},
      {"vasarhelyi.flock_speed_mps", real(v.flock_speed_mps)},
      {"vasarhelyi.max_speed_mps", real(v.max_speed_mps)},
      {"vasarhelyi.repulsion_range_m", real(v.repulsion_range_m)},
      {"vasarhelyi.repulsion_gain_per_s", real(v.repulsion_gain_per_s)},
      {"vasarhelyi.friction_range_m", real(v.friction_range_m)},
      {"vasarhelyi.friction_gain", real(v.friction_gain)},
      {"vasarhelyi.friction_slack_mps", real(v.friction_slack_mps)},
      {"vasarhelyi.friction_slope_per_s", real(v.friction_slope_per_s)},
      {"vasarhelyi.friction_accel_mps2", real(v.friction_accel_mps2)},
      {"vasarhelyi.cohesion_range_m", real(v.cohesion_range_m)},
      {"vasarhelyi.cohesion_gain_per_s", real(v.cohesion_gain_per_s)},
      {"vasarhelyi.leader_gain", real(v.leader_gain)},
      {"olfati.desired_distance_m", real(os.desired_distance_m)},
      {"olfati.range_ratio", real(os.range_ratio)},
      {"olfati.sigma_epsilon", real(os.sigma_epsilon)},
      {"olfati.bump_h", real(os.bump_h)},
      {"olfati.phi_a", real(os.phi_a)},
      {"olfati.phi_b", real(os.phi_b)},
      {"olfati.gradient_gain", real(os.gradient_gain)},
      {"olfati.consensus_gain", real(os.consensus_gain)},
      {"olfati.leader_position_gain", real(os.leader_position_gain)},
      {"olfati.leader_velocity_gain", real(os.leader_velocity_gain)},
      {"olfati.max_input_mps2", real(os.max_input_mps2)},
      {"olfati.max_speed_mps", real(os.max_speed_mps)},
      {"vehicle.kind", text(veh.kind)},
      {"vehicle.time_constant_s", real(veh.time_constant_s)},
      {"vehicle.delay_s", real(veh.delay_s)},
      {"vehicle.noise_mps", real(veh.noise_mps)},
      {"vehicle.substep_s", real(veh.substep_s)},
      {"vehicle.max_speed_mps", real(veh.max_speed_mps)},
      {"scenario.name", text(sc.name)},
      {"scenario.vehicles", integer(sc.vehicles)},
      {"scenario.duration_s", real(sc.duration_s)},
      {"scenario.init_box_m", real(sc.init_box_m)},
      {"scenario.init_box_scaling", choice(sc.init_box_fixed, "grow", "fixed")},
      {"scenario.init_min_spacing_m", real(sc.init_min_spacing_m)},
      {"scenario.altitude_m", real(sc.altitude_m)},
      {"path.kind", text(pa.kind)},
      {"path.start_x_m", real(pa.start_m.x())},
      {"path.start_y_m", real(pa.start_m.y())},
      {"path.speed_mps", real(pa.speed_mps)},
      {"path.hold_s", real(pa.hold_s)},
      {"path.heading_deg", degrees(pa.heading_rad)},
      {"path.s_leg_m", real(pa.s_leg_m)},
      {"path.s_radius_m", real(pa.s_radius_m)},
      {"path.circle_radius_m", real(pa.circle_radius_m)},
      {"path.waypoints_file", text(waypoints_file)},
      {"failsafe.pose_timeout_s", real(fs.pose_timeout_s)},
      {"failsafe.land_after_s", real(fs.land_after_s)},
      {"failsafe.leader_timeout_s", real(fs.leader_timeout_s)},
      {"failsafe.neighbour_timeout_s", real(fs.neighbour_timeout_s)},
      {"failsafe.command_timeout_s", real(fs.command_timeout_s)},
      {"failsafe.link_window_s", real(fs.link_window_s)},
      {"failsafe.link_hold_loss_fraction", real(fs.link_hold_loss_fraction)},
      {"failsafe.link_resume_loss_fraction", real(fs.link_resume_loss_fraction)},
      {"failsafe.link_land_after_s", real(fs.link_land_after_s)},
      {"failsafe.reconnect_hold_s", real(fs.reconnect_hold_s)},
      {"dds.cell_size_m", real(p.cells.cell_size_m)},
      {"dds.cell_hysteresis_m", real(p.cells.hysteresis_m)},
  };
}

std::expected<Preset, ConfigError> preset_from_table(const ConfigTable& table, std::string name,
                                                     std::string_view origin) {
  Preset p;
  p.name = std::move(name);
  std::string waypoints_file;
  auto& m = p.mrf;
  auto& v = p.vasarhelyi;
  auto& os = p.olfati;
  auto& veh = p.vehicle;
  auto& sc = p.scenario;
  auto& pa = sc.path;
  auto& fs = p.failsafe;
  const auto keys = bindings(p, waypoints_file);
  for (const auto& [key, entry] : table) {
    auto it = keys.find(key);
    if (it == keys.end()) return fail(origin, entry.line, "unknown key '" + key + "'");
    if (auto ok = it->second.set(entry.value); !ok)
      return fail(origin, entry.line, "bad value for '" + key + "': " + ok.error());
  }
  auto line_of = [&](const std::string& key) {
    auto it = table.find(key);
    return it == table.end() ? 0 : it->second.line;  // -1: it came from --set
  };
  if (p.controller != "mrf" && p.controller != "vasarhelyi" && p.controller != "olfati-saber")
    return fail(origin, line_of("preset.controller"), "bad value for 'preset.controller': '" + p.controller +
                                                          "' (expected mrf, vasarhelyi or olfati-saber)");
  if (auto ok = m.validate(); !ok) return fail(origin, line_of("mrf." + ok.error().field), "mrf." + ok.error().message);
  if (auto ok = v.validate(); !ok)
    return fail(origin, line_of("vasarhelyi." + ok.error().field), "vasarhelyi." + ok.error().message);
  if (auto ok = os.validate(); !ok)
    return fail(origin, line_of("olfati." + ok.error().field), "olfati." + ok.error().message);
  if (auto ok = veh.validate(); !ok)
    return fail(origin, line_of("vehicle." + ok.error().field), "vehicle." + ok.error().message);
  if (auto ok = p.cells.validate(); !ok)
    return fail(origin, line_of("dds." + ok.error().field), "dds." + ok.error().message);
  if (sc.vehicles < 1 || sc.vehicles > kMaxVehicles)
    return fail(origin, line_of("scenario.vehicles"), "scenario.vehicles = " + std::to_string(sc.vehicles) +
                                                          " must be in 1.." + std::to_string(kMaxVehicles));
  if (!(sc.duration_s > 0)) return fail(origin, line_of("scenario.duration_s"), "scenario.duration_s must be > 0");
  if (!(sc.init_box_m >= 0)) return fail(origin, line_of("scenario.init_box_m"), "scenario.init_box_m must be >= 0");
  if (!(sc.altitude_m >= kMinAltitudeM && sc.altitude_m <= kMaxAltitudeM))
    return fail(origin, line_of("scenario.altitude_m"), "scenario.altitude_m = " + std::to_string(sc.altitude_m) +
                                                            " must be in 0.2..10 m");
  if (!(sc.init_min_spacing_m >= 0)) return fail(origin, line_of("scenario.init_min_spacing_m"), "scenario.init_min_spacing_m must be >= 0");
  for (const auto& [key, val] : {std::pair{"failsafe.pose_timeout_s", fs.pose_timeout_s},
                                 {"failsafe.land_after_s", fs.land_after_s},
                                 {"failsafe.leader_timeout_s", fs.leader_timeout_s},
                                 {"failsafe.neighbour_timeout_s", fs.neighbour_timeout_s},
                                 {"failsafe.command_timeout_s", fs.command_timeout_s},
                                 {"failsafe.link_window_s", fs.link_window_s},
                                 {"failsafe.link_land_after_s", fs.link_land_after_s},
                                 {"failsafe.reconnect_hold_s", fs.reconnect_hold_s}}) {
    if (!(val > 0 && val < 60)) return fail(origin, line_of(key), std::string(key) + " must be in (0, 60) s");
  }
  for (const auto& [key, val] : {std::pair{"failsafe.link_hold_loss_fraction", fs.link_hold_loss_fraction},
                                 {"failsafe.link_resume_loss_fraction", fs.link_resume_loss_fraction}}) {
    if (!(val > 0 && val <= 1)) return fail(origin, line_of(key), std::string(key) + " must be in (0, 1]");
  }
  if (!(fs.link_resume_loss_fraction < fs.link_hold_loss_fraction))
    return fail(origin, line_of("failsafe.link_resume_loss_fraction"),
                "failsafe.link_resume_loss_fraction must be below failsafe.link_hold_loss_fraction");
  if (!waypoints_file.empty()) {
    std::filesystem::path wp(waypoints_file);
    if (wp.is_relative() && origin != "<text>") wp = std::filesystem::path(std::string(origin)).parent_path() / wp;
    auto content = slurp(wp.string());
    if (!content) return fail(origin, line_of("path.waypoints_file"), "path.waypoints_file: " + content.error());
    auto pts = core::parse_waypoints(*content);
    if (!pts) return fail(origin, line_of("path.waypoints_file"), "path.waypoints_file '" + wp.string() + "': " + pts.error());
    pa.waypoints_m = *pts;
  }
  if (auto path = core::make_path(pa); !path) return fail(origin, line_of("path.kind"), "path: " + path.error());
  return p;
}

std::expected<std::string, ConfigError> preset_value(const Preset& preset, std::string_view key) {
  Preset copy = preset;
  std::string waypoints_file;
  const auto keys = bindings(copy, waypoints_file);
  const auto it = keys.find(key);
  if (it == keys.end()) {
    std::string known;
    for (const auto& [k, b] : keys) known += (known.empty() ? "" : ", ") + k;
    return std::unexpected(ConfigError{"unknown key '" + std::string(key) + "' (known: " + known + ")"});
  }
  return it->second.get();
}

std::string scenario_dir() {
  return common::data_path("scenarios", "FLOCK_SCENARIO_DIR");
}

namespace {

struct Resolved {
  std::string path;
  std::string name;
};

std::expected<Resolved, ConfigError> resolve(const std::string& name_or_path, const std::string& dir,
                                             const char* what) {
  namespace fs = std::filesystem;
  const bool looks_like_path = name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".conf");
  if (looks_like_path) return Resolved{name_or_path, fs::path(name_or_path).stem().string()};
  const std::string path = (fs::path(dir) / (name_or_path + ".conf")).string();
  if (fs::exists(path)) return Resolved{path, name_or_path};
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".conf") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  return std::unexpected(ConfigError{std::string("unknown ") + what + " '" + name_or_path + "' (available: " +
                                     (known.empty() ? "none found in " + dir : known) + ")"});
}

}  // namespace

std::expected<void, ConfigError> add_override(ConfigTable& table, std::string_view assignment) {
  const auto eq = assignment.find('=');
  const auto key = trim(assignment.substr(0, eq == std::string_view::npos ? 0 : eq));
  const auto dot = key.find('.');
  if (eq == std::string_view::npos || dot == std::string_view::npos || !valid_name(key.substr(0, dot)) ||
      !valid_name(key.substr(dot + 1)) || trim(assignment.substr(eq + 1)).empty())
    return std::unexpected(ConfigError{"--set '" + std::string(assignment) + "': expected section.key=value"});
  table[std::string(key)] = ConfigEntry{std::string(trim(assignment.substr(eq + 1))), -1};
  return {};
}

std::expected<Preset, ConfigError> load_preset(const std::string& name_or_path, const std::string& scenario,
                                               const ConfigTable& overrides) {
  auto preset = resolve(name_or_path, preset_dir(), "preset");
  if (!preset) return std::unexpected(preset.error());
  auto table = read_config_file(preset->path);
  if (!table) return std::unexpected(table.error());
  if (!scenario.empty()) {
    auto sc = resolve(scenario, scenario_dir(), "scenario");
    if (!sc) return std::unexpected(sc.error());
    auto overlay = read_config_file(sc->path);
    if (!overlay) return std::unexpected(overlay.error());
    for (const auto& [key, entry] : *overlay) {
      if (!key.starts_with("scenario.") && !key.starts_with("path."))
        return fail(sc->path, entry.line, "a scenario file may only set scenario.* and path.* keys, not '" + key + "'");
      (*table)[key] = entry;
    }
  }
  for (const auto& [key, entry] : overrides) (*table)[key] = entry;
  return preset_from_table(*table, preset->name, preset->path);
}

std::expected<Preset, ConfigError> load_preset(const std::string& name_or_path) {
  return load_preset(name_or_path, "");
}

}  // namespace flock::config
