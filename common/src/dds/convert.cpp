#include "flock/common/dds/convert.hpp"

namespace flock::dds {

core::VehicleState to_core(const msg::UavState& s, bool planar) {
  core::VehicleState v;
  v.id = static_cast<int>(s.id());
  v.role = s.role() == msg::ROLE_LEADER ? core::Role::kLeader : core::Role::kFollower;
  v.position_m = to_vec(s.position_enu_m());
  v.velocity_mps = to_vec(s.velocity_enu_mps());
  v.last_input_mps2 = to_vec(s.last_input_enu_mps2());
  if (planar) {
    v.position_m.z() = 0.0;
    v.velocity_mps.z() = 0.0;
    v.last_input_mps2.z() = 0.0;
  }
  return v;
}

core::ReportedFlight reported_flight(const msg::UavState& s) {
  switch (s.mode()) {
    case msg::MODE_HOLD:
      return s.reason() == msg::REASON_POSE_LOST ? core::ReportedFlight::kHoldPoseLost : core::ReportedFlight::kNominal;
    case msg::MODE_LANDING: return core::ReportedFlight::kLanding;
    case msg::MODE_LANDED: return core::ReportedFlight::kLanded;
    case msg::MODE_EMERGENCY: return core::ReportedFlight::kEmergency;
    default: return core::ReportedFlight::kNominal;
  }
}

msg::Mode to_msg(failsafe::Mode m) { return static_cast<msg::Mode>(static_cast<int>(m)); }
msg::Reason to_msg(failsafe::Reason r) { return static_cast<msg::Reason>(static_cast<int>(r)); }
failsafe::Mode from_msg(msg::Mode m) { return static_cast<failsafe::Mode>(static_cast<int>(m)); }
failsafe::Reason from_msg(msg::Reason r) { return static_cast<failsafe::Reason>(static_cast<int>(r)); }
failsafe::Mission from_msg(msg::MissionKind k) { return static_cast<failsafe::Mission>(static_cast<int>(k)); }
msg::MissionKind to_msg(failsafe::Mission m) { return static_cast<msg::MissionKind>(static_cast<int>(m)); }

static_assert(static_cast<int>(msg::MODE_EMERGENCY) == static_cast<int>(failsafe::Mode::kEmergency));
static_assert(static_cast<int>(msg::REASON_EMERGENCY_STOP) == static_cast<int>(failsafe::Reason::kEmergencyStop));
static_assert(static_cast<int>(msg::REASON_LINK_DEGRADED) == static_cast<int>(failsafe::Reason::kLinkDegraded));
static_assert(static_cast<int>(msg::MISSION_JOG) == static_cast<int>(failsafe::Mission::kJog));

}  // namespace flock::dds
