#include "flock/natnet/body_map.hpp"

#include "flock/common/number_parse.hpp"

#include <cmath>
#include <cstdint>

namespace flock::natnet {
std::expected<BodyMapping, std::string> parse_body_mapping(std::string_view text) {
  const auto colon = text.find(':');
  const auto bad = [&](std::string_view why) {
    return std::unexpected("--body '" + std::string(text) + "': " + std::string(why) +
                           " (expected RIGID_BODY_ID:VEHICLE_ID, e.g. 2:3)");
  };
  if (colon == std::string_view::npos) return bad("no ':'");
  const auto body = parse::integer_in(text.substr(0, colon), "rigid body id", INT32_MIN, INT32_MAX);
  if (!body) return bad(body.error());
  const auto vehicle = parse::vehicle_id(text.substr(colon + 1), "vehicle id");
  if (!vehicle) return bad(vehicle.error());
  return BodyMapping{static_cast<std::int32_t>(*body), static_cast<int>(*vehicle)};
}

std::expected<void, std::string> BodyMap::add(BodyMapping mapping) {
  if (by_body_.contains(mapping.rigid_body_id)) {
    return std::unexpected("rigid body " + std::to_string(mapping.rigid_body_id) + " is mapped twice");
  }
  for (const auto& [body, vehicle] : by_body_) {
    if (vehicle == mapping.vehicle_id) {
      return std::unexpected("vehicle " + std::to_string(mapping.vehicle_id) + " is mapped to rigid bodies " +
                             std::to_string(body) + " and " + std::to_string(mapping.rigid_body_id));
    }
  }
  by_body_.emplace(mapping.rigid_body_id, mapping.vehicle_id);
  return {};
}

std::optional<int> BodyMap::vehicle_for(std::int32_t rigid_body_id) const {
  const auto it = by_body_.find(rigid_body_id);
  if (it == by_body_.end()) return std::nullopt;
  return it->second;
}

PoseExtraction extract_poses(const FrameOfData& frame, const BodyMap& map, UpAxis up) {
  PoseExtraction out;
  for (const auto& rb : frame.rigid_bodies) {
    const auto vehicle = map.vehicle_for(rb.id);
    if (!vehicle) {
      ++out.unmapped;
      continue;
    }
    if (!rb.tracking_valid) {
      ++out.untracked;
      continue;
    }
    const bool finite = std::isfinite(rb.position_m.x) && std::isfinite(rb.position_m.y) &&
                        std::isfinite(rb.position_m.z);
    if (!finite || !is_valid_orientation(rb.orientation)) {
      ++out.invalid;
      continue;
    }
    VehiclePose pose;
    pose.vehicle_id = *vehicle;
    pose.rigid_body_id = rb.id;
    pose.frame_number = frame.frame_number;
    pose.timestamp_s = frame.timestamp_s;
    pose.position_enu_m = position_to_enu(rb.position_m, up);
    pose.orientation_enu = orientation_to_enu(rb.orientation, up);
    pose.mean_error_m = rb.mean_error_m;
    out.poses.push_back(pose);
  }
  return out;
}

}  // namespace flock::natnet
