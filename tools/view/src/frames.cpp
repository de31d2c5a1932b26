#include "flock/view/frames.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace flock::view {
namespace {

using common::Json;
using common::json_number;

Json vec(const core::Vec3& v) { return {{"x", json_number(v.x(), 4)}, {"y", json_number(v.y(), 4)}, {"z", json_number(v.z(), 4)}}; }

Json foxglove_time(std::int64_t ns) {
  return {{"sec", static_cast<std::int64_t>(ns / 1'000'000'000)}, {"nsec", static_cast<std::int64_t>(ns % 1'000'000'000)}};
}

Json colour(const std::string& mode, double alpha) {
  const Rgb c = mode_colour(mode);
  return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", alpha}};
}

Json identity_orientation() { return {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}; }

/// The rotation taking +x to `d` (unit), as a quaternion: Foxglove's arrows point along +x.
Json orientation_along(const core::Vec3& d) {
  const core::Vec3 x(1, 0, 0);
  const core::Vec3 axis = x.cross(d);
  const double w = 1.0 + x.dot(d);
  if (w < 1e-9) return {{"x", 0}, {"y", 0}, {"z", 1}, {"w", 0}};  // opposite: half a turn about z
  const double n = std::sqrt(axis.squaredNorm() + w * w);
  return {{"x", axis.x() / n}, {"y", axis.y() / n}, {"z", axis.z() / n}, {"w", w / n}};
}

}  // namespace

Rgb mode_colour(const std::string& mode) {
  if (mode == "FLOCKING") return {0.16, 0.63, 0.30};
  if (mode == "HOLD") return {0.95, 0.65, 0.10};
  if (mode == "LANDING" || mode == "LANDED") return {0.25, 0.45, 0.85};
  if (mode == "EMERGENCY") return {0.85, 0.10, 0.10};
  return {0.55, 0.55, 0.55};  // WAITING, unknown
}

std::optional<core::InstantMetrics> metrics_of(const std::vector<VehicleView>& vehicles, double collision_radius_m) {
  if (vehicles.size() < 2) return std::nullopt;
  std::vector<core::VehicleState> states;
  std::vector<std::vector<int>> neighbours;
  states.reserve(vehicles.size());
  for (const auto& v : vehicles) {
    core::VehicleState s;
    s.id = v.id;
    s.role = v.leader ? core::Role::kLeader : core::Role::kFollower;
    s.position_m = v.position_m;
    s.velocity_mps = v.velocity_mps;
    states.push_back(s);
    neighbours.push_back(v.leader ? std::vector<int>{} : v.neighbour_ids);
  }
  return core::compute_instant_metrics(states, neighbours, collision_radius_m);
}

Json metrics_json(const Snapshot& s) {
  Json j{{"t_s", json_number(s.t_s, 3)}, {"vehicles", s.vehicles.size()}};
  if (s.metrics) {
    j["order"] = json_number(s.metrics->order, 4);
    j["d_min_m"] = json_number(s.metrics->d_min_m, 4);
    j["d_avg_m"] = json_number(s.metrics->d_avg_m, 4);
    j["d_max_m"] = json_number(s.metrics->d_max_m, 4);
    j["unsafe"] = s.metrics->unsafe;
  } else {
    for (const char* k : {"order", "d_min_m", "d_avg_m", "d_max_m", "unsafe"}) j[k] = nullptr;
  }
  j["effort_mps2"] = json_number(s.effort_mps2, 4);
  return j;
}

Json frame_json(const Snapshot& s) {
  Json vehicles = Json::array();
  for (const auto& v : s.vehicles) {
    Json n = Json::array();
    for (int id : v.neighbour_ids) n.push_back(id);
    vehicles.push_back({{"id", v.id},
                        {"leader", v.leader},
                        {"mode", v.mode},
                        {"reason", v.reason},
                        {"p", {json_number(v.position_m.x(), 4), json_number(v.position_m.y(), 4), json_number(v.position_m.z(), 4)}},
                        {"v", {json_number(v.velocity_mps.x(), 4), json_number(v.velocity_mps.y(), 4), json_number(v.velocity_mps.z(), 4)}},
                        {"neighbours", std::move(n)},
                        {"deadline_misses", v.deadline_misses},
                        {"rejected", v.samples_rejected},
                        {"age_s", json_number(v.age_s, 3)},
                        {"battery_pct", v.battery_pct ? json_number(*v.battery_pct, 1) : Json(nullptr)},
                        {"link_ok", v.link_ok ? Json(*v.link_ok) : Json(nullptr)},
                        {"bridge_state", v.bridge_state}});
  }
  Json j{{"type", "frame"}, {"t_s", json_number(s.t_s, 3)}, {"vehicles", std::move(vehicles)}};
  j["metrics"] = metrics_json(s);
  return j;
}

Json scene_update_json(const Snapshot& s) {
  const Json t = foxglove_time(s.stamp_ns);
  const Json zero{{"sec", 0}, {"nsec", 0}};
  Json entities = Json::array();
  for (const auto& v : s.vehicles) {
    const Json p = vec(v.position_m);
    Json pose{{"position", p}, {"orientation", identity_orientation()}};
    Json spheres = Json::array({{{"pose", pose},
                                 {"size", {{"x", 0.24}, {"y", 0.24}, {"z", 0.24}}},
                                 {"color", colour(v.mode, v.leader ? 1.0 : 0.85)}}});
    Json arrows = Json::array();
    const double speed = v.velocity_mps.norm();
    if (speed > 1e-3) {
      arrows.push_back({{"pose", {{"position", p}, {"orientation", orientation_along(v.velocity_mps / speed)}}},
                        {"shaft_length", json_number(speed, 4)},
                        {"shaft_diameter", 0.03},
                        {"head_length", 0.08},
                        {"head_diameter", 0.07},
                        {"color", colour(v.mode, 1.0)}});
    }
    Json lines = Json::array();
    for (int id : v.neighbour_ids) {
      for (const auto& o : s.vehicles) {
        if (o.id != id) continue;
        lines.push_back({{"type", 2},  // LINE_LIST
                         {"pose", {{"position", {{"x", 0}, {"y", 0}, {"z", 0}}}, {"orientation", identity_orientation()}}},
                         {"thickness", 0.01},
                         {"scale_invariant", false},
                         {"points", Json::array({p, vec(o.position_m)})},
                         {"color", {{"r", 0.5}, {"g", 0.5}, {"b", 0.5}, {"a", 0.6}}},
                         {"colors", Json::array()},
                         {"indices", Json::array()}});
      }
    }
    Json text_pose{{"position", {{"x", v.position_m.x()}, {"y", v.position_m.y()}, {"z", v.position_m.z() + 0.25}}},
                   {"orientation", identity_orientation()}};
    Json texts = Json::array({{{"pose", text_pose},
                               {"billboard", true},
                               {"font_size", 14},
                               {"scale_invariant", true},
                               {"color", {{"r", 1}, {"g", 1}, {"b", 1}, {"a", 1}}},
                               {"text", (v.leader ? "leader " : "") + std::to_string(v.id) + " " + v.mode}}});
    entities.push_back({{"timestamp", t},
                        {"frame_id", "world"},
                        {"id", "vehicle-" + std::to_string(v.id)},
                        {"lifetime", zero},
                        {"frame_locked", false},
                        {"metadata", Json::array({{{"key", "mode"}, {"value", v.mode}}, {{"key", "reason"}, {"value", v.reason}}})},
                        {"arrows", std::move(arrows)},
                        {"cubes", Json::array()},
                        {"spheres", std::move(spheres)},
                        {"cylinders", Json::array()},
                        {"lines", std::move(lines)},
                        {"triangles", Json::array()},
                        {"texts", std::move(texts)},
                        {"models", Json::array()}});
  }
  return {{"deletions", Json::array()}, {"entities", std::move(entities)}};
}

}  // namespace flock::view
