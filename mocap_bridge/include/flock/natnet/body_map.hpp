#pragma once
// Rigid-body id -> vehicle id mapping (`--body 2:3` means rigid body 2 is vehicle 3) and the
// extraction of ENU vehicle poses from a frame. Unmapped bodies, untracked bodies (tracking_valid
// false) and bodies with a non-finite position or a degenerate quaternion give no pose; they are
// counted instead.

#include "flock/natnet/frame_conversion.hpp"
#include "flock/natnet/messages.hpp"

#include <cstdint>
#include <expected>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flock::natnet {

struct BodyMapping {
  std::int32_t rigid_body_id = 0;
  int vehicle_id = 0;
};

/// "RB:VEHICLE", both integers, vehicle >= 1.
[[nodiscard]] std::expected<BodyMapping, std::string> parse_body_mapping(std::string_view text);

class BodyMap {
 public:
  /// Fails when the rigid body or the vehicle is already mapped.
  [[nodiscard]] std::expected<void, std::string> add(BodyMapping mapping);
  [[nodiscard]] std::optional<int> vehicle_for(std::int32_t rigid_body_id) const;
  [[nodiscard]] bool empty() const { return by_body_.empty(); }
  [[nodiscard]] std::size_t size() const { return by_body_.size(); }

 private:
  std::map<std::int32_t, int> by_body_;
};

struct VehiclePose {
  int vehicle_id = 0;
  std::int32_t rigid_body_id = 0;
  std::int32_t frame_number = 0;
  double timestamp_s = 0.0;  ///< server time of the frame
  Vec3d position_enu_m;
  Quatd orientation_enu;
  float mean_error_m = 0.0F;
};

struct PoseExtraction {
  std::vector<VehiclePose> poses;
  std::size_t untracked = 0;
  std::size_t unmapped = 0;
  std::size_t invalid = 0;  ///< non-finite position or degenerate quaternion
};

[[nodiscard]] PoseExtraction extract_poses(const FrameOfData& frame, const BodyMap& map, UpAxis up);

}  // namespace flock::natnet
