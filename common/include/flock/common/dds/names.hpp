#pragma once
// The DDS names of the swarm's topics and types, plain or as ROS 2 maps them (docs/interop.md).
//   plain:  topic "state", type "flock::msg::UavState", the swarm name is the DDS partition;
//   ROS 2:  topic "rt/<swarm>/state", type "flock_msgs::msg::dds_::UavState_", no partition: the
//           swarm name is the ROS 2 namespace (ROS 2 does not use partitions), so
//           `ros2 topic echo /flock/state` reads swarm "flock".
// Pure string functions: no DDS.

#include <cstdint>
#include <expected>
#include <string>
#include <string_view>

namespace flock::dds {

struct Naming {
  bool ros2 = false;
  std::string swarm = "flock";
};

/// The DDS topic name of the swarm topic `topic` ("state", "pose", ...).
std::string dds_topic_name(std::string_view topic, const Naming& naming);
/// The DDS type name for the IDL type `idl_type` ("flock::msg::UavState").
std::string dds_type_name(std::string_view idl_type, const Naming& naming);
/// The partition the swarm's endpoints use: the swarm name, or none ("") with ROS 2 names.
std::string dds_partition(const Naming& naming);
/// Spatial partitions (plain names only; docs/swarm.md "Spatial partitions"): the partition of
/// cell (ix, iy), "<swarm>.c.<ix>.<iy>"; the leader's, "<swarm>.leader"; and "<swarm>.c.*", a
/// writer pattern that matches every cell (flock-ctl inject reaches every agent with it).
/// "<swarm>.c.": what every cell partition of the swarm starts with.
std::string cell_partition_prefix(const Naming& naming);
std::string cell_partition(const Naming& naming, std::int64_t ix, std::int64_t iy);
std::string leader_partition(const Naming& naming);
std::string every_cell_partition(const Naming& naming);
/// Vehicle pose partitions (plain names only): "<swarm>.p.<id>", where flock-sim and
/// flock-mocap-bridge publish vehicle id's pose at the full rate for that vehicle's own agent
/// (the other agents get a decimated copy in the cells); "<swarm>.p." what each starts with;
/// "<swarm>.p.*", a writer pattern that matches every one.
std::string pose_partition_prefix(const Naming& naming);
std::string pose_partition(const Naming& naming, std::uint32_t id);
std::string every_pose_partition(const Naming& naming);
/// Not empty; with ROS 2 names also a ROS 2 name token: letters, digits and '_', not starting
/// with a digit, no "__" (ROS 2's topic name rules). The error names the bad value.
std::expected<void, std::string> check_swarm_name(const Naming& naming);

}  // namespace flock::dds
