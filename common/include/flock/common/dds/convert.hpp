#pragma once
// Conversions between the IDL samples and core's plain types, done once at the node boundary so
// that core never sees a DDS type. Mode/reason enums map one to one.

#include "flock/common/failsafe/mode_machine.hpp"

#include <flock/core/lost_vehicles.hpp>
#include <flock/core/types.hpp>
#include <flock/msg/flock_msgs.h>

namespace flock::dds {

inline core::Vec3 to_vec(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
inline msg::Vector3 to_msg(const core::Vec3& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

/// The state sample as core sees it. `planar` zeroes z, for 2-D controllers.
core::VehicleState to_core(const msg::UavState& s, bool planar);
/// The state's mode and reason as the neighbour safety rules of core see them.
core::ReportedFlight reported_flight(const msg::UavState& s);

msg::Mode to_msg(failsafe::Mode m);
msg::Reason to_msg(failsafe::Reason r);
failsafe::Mode from_msg(msg::Mode m);
failsafe::Reason from_msg(msg::Reason r);
failsafe::Mission from_msg(msg::MissionKind k);
msg::MissionKind to_msg(failsafe::Mission m);

}  // namespace flock::dds
