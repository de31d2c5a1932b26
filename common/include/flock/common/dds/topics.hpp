#pragma once
// The swarm's topics (architecture.md, "Topics"): name, IDL type and the XML profile that holds the
// QoS of each endpoint. Deadlines depend on the control period, so they are the one QoS set in code:
// deadline = deadline_periods × period (pose: the control period, since pose sources publish at
// least that fast). Everything else (reliability, history, durability, liveliness) lives in
// config/dds/flock_profiles.xml under "<topic>_writer" / "<topic>_reader". kName is the swarm's name
// of the topic and of its profiles; the DDS topic and type names derive from it (names.hpp).

#include <flock/msg/flock_msgsPubSubTypes.h>

#include <optional>
#include <string>
#include <type_traits>

namespace flock::dds {

template <class Msg>
struct TopicTraits;

template <>
struct TopicTraits<msg::MocapPose> {
  using PubSubType = msg::MocapPosePubSubType;
  static constexpr const char* kName = "pose";
};
/// The 10 Hz airframe copies of the poses (VehiclePoseWriters, spatial.hpp; docs/swarm.md "Spatial
/// partitions"): the MocapPose type on a topic of their own, "airframe_pose", so that their writers
/// never meet the readers of the full-rate poses. Fast DDS 2.9 (EDP::valid_matching) compares a
/// writer's and a reader's QoS before their partitions and reports an incompatible QoS even when the
/// partitions never overlap: on "pose", each copy's writer (deadline 0.3 s) was refused by every
/// reader asking for the pose deadline (an agent's own pose: 3·Δt), and both sides logged an error.
/// A type of its own only so that it has TopicTraits of its own: no member added, its PubSubType
/// reads and writes it as the MocapPose it is (a standard-layout base at the same address).
struct AirframePose : msg::MocapPose {
  AirframePose() = default;
  explicit AirframePose(const msg::MocapPose& pose) : msg::MocapPose(pose) {}
};
static_assert(sizeof(AirframePose) == sizeof(msg::MocapPose) && std::is_standard_layout_v<AirframePose>,
              "AirframePose must be a MocapPose as the MocapPose PubSubType sees it");
template <>
struct TopicTraits<AirframePose> {
  using PubSubType = msg::MocapPosePubSubType;
  static constexpr const char* kName = "airframe_pose";
};
template <>
struct TopicTraits<msg::UavState> {
  using PubSubType = msg::UavStatePubSubType;
  static constexpr const char* kName = "state";
};
template <>
struct TopicTraits<msg::VelocityCommand> {
  using PubSubType = msg::VelocityCommandPubSubType;
  static constexpr const char* kName = "velocity_command";
};
template <>
struct TopicTraits<msg::MissionCommand> {
  using PubSubType = msg::MissionCommandPubSubType;
  static constexpr const char* kName = "mission_command";
};
template <>
struct TopicTraits<msg::SwarmMetrics> {
  using PubSubType = msg::SwarmMetricsPubSubType;
  static constexpr const char* kName = "metrics";
};
template <>
struct TopicTraits<msg::VehicleStatus> {
  using PubSubType = msg::VehicleStatusPubSubType;
  static constexpr const char* kName = "vehicle_status";
};

/// Per-endpoint QoS that code decides; nullopt keeps the XML profile's value.
struct EndpointOptions {
  std::optional<double> deadline_s;
  /// Reader only: SQL content filter on the topic (e.g. "id = 3"), applied writer-side where the
  /// transport allows. A filter Fast DDS refuses falls back to the plain topic with a warning.
  /// The nodes do not use it: Fast DDS 2.9's writer-side filtering crashed pose writers (see
  /// vehicle_node.cpp). Only the DDS round-trip benchmark (flock-dds-ping) still measures it; a
  /// filter needs the TypeObjects registered, which only flock-dds-ping does (flock::idl_typeobject).
  std::optional<std::string> content_filter;
  /// Reader only: VOLATILE durability, so the reader gets no history written before it matched
  /// (a restarted actuator bridge must not replay an old TAKEOFF).
  bool volatile_durability = false;
};

inline EndpointOptions with_deadline(double deadline_s) {
  EndpointOptions o;
  o.deadline_s = deadline_s;
  return o;
}
inline EndpointOptions with_deadline_and_filter(double deadline_s, std::string filter) {
  EndpointOptions o;
  o.deadline_s = deadline_s;
  o.content_filter = std::move(filter);
  return o;
}

}  // namespace flock::dds
