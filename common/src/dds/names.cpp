#include "flock/common/dds/names.hpp"

#include <cctype>

namespace flock::dds {
namespace {
// ROS 2's names: package "flock_msgs" (ros2/flock_msgs), interface kind "msg", and rosidl's DDS
// mangling: a "dds_" module and a trailing '_' on the type.
constexpr std::string_view kIdlModule = "flock::msg::";
constexpr std::string_view kRos2Module = "flock_msgs::msg::dds_::";
}  // namespace

std::string dds_topic_name(std::string_view topic, const Naming& naming) {
  if (!naming.ros2) return std::string(topic);
  return "rt/" + naming.swarm + "/" + std::string(topic);
}

std::string dds_type_name(std::string_view idl_type, const Naming& naming) {
  if (!naming.ros2 || !idl_type.starts_with(kIdlModule)) return std::string(idl_type);
  return std::string(kRos2Module) + std::string(idl_type.substr(kIdlModule.size())) + "_";
}

std::string dds_partition(const Naming& naming) { return naming.ros2 ? std::string() : naming.swarm; }

std::string cell_partition_prefix(const Naming& naming) { return naming.swarm + ".c."; }
std::string cell_partition(const Naming& naming, std::int64_t ix, std::int64_t iy) {
  return cell_partition_prefix(naming) + std::to_string(ix) + "." + std::to_string(iy);
}
std::string leader_partition(const Naming& naming) { return naming.swarm + ".leader"; }
std::string every_cell_partition(const Naming& naming) { return cell_partition_prefix(naming) + "*"; }
std::string pose_partition_prefix(const Naming& naming) { return naming.swarm + ".p."; }
std::string pose_partition(const Naming& naming, std::uint32_t id) {
  return pose_partition_prefix(naming) + std::to_string(id);
}
std::string every_pose_partition(const Naming& naming) { return pose_partition_prefix(naming) + "*"; }

std::expected<void, std::string> check_swarm_name(const Naming& naming) {
  const std::string& s = naming.swarm;
  if (s.empty()) return std::unexpected(std::string("--swarm must not be empty"));
  if (!naming.ros2) return {};
  const auto bad = [&s](const char* why) {
    return std::unexpected("--swarm '" + s + "' is not a ROS 2 namespace name (" + why +
                           "); with --ros2-names it becomes the topic prefix rt/<swarm>/");
  };
  if (std::isdigit(static_cast<unsigned char>(s.front())) != 0) return bad("it must not start with a digit");
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_') return bad("letters, digits and '_' only");
  }
  if (s.find("__") != std::string::npos) return bad("no repeated '_'");
  return {};
}

}  // namespace flock::dds
