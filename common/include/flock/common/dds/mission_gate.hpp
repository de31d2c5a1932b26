#pragma once
// MissionGate: the one rule that decides whether a received MissionCommand is applied, shared by
// the agents, the leader, the sim and the Tello bridge.
//   1. EMERGENCY_STOP always passes, whatever its stamp, writer or seq.
//   2. Any other mission stamped more than max_future_stamp_s ahead of the receiver's wall clock is
//      refused, with a warning that names the sender (writer GUID): a host whose clock runs ahead
//      must not be able to order the swarm around, nor shadow later commands.
//   3. Missions are ordered per writer (writer GUID + seq): a sample whose seq is not above the
//      last one accepted from the same writer is a duplicate or a replay, and is dropped. Stamps of
//      different writers are never compared (their hosts' clocks may differ).
// ArmingGuard: after an accepted TAKEOFF, EMERGENCY-mode velocity commands that were already in
// flight must not switch the motors off again. They are ignored until the vehicle's commander sends
// a non-EMERGENCY command (it has applied the TAKEOFF: an arming epoch without a clock). A commander
// that never applies the TAKEOFF is not obeyed at all (no command: the bridge hovers, then lands);
// an EMERGENCY_STOP mission always acts, so a new e-stop does not depend on these commands. check() and ArmingGuard are pure: times are arguments (monotonic s, wall ns).
// admit() is the nodes' entry point: check() at the wall clock's now, logged (warnings rate-free:
// refusals are rare and each one matters).

#include <flock/msg/flock_msgs.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/logger.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace flock::dds {

/// A writer's GUID (12-byte prefix + 4-byte entity id), as carried in SampleInfo.
using WriterGuid = std::array<std::uint8_t, 16>;

/// "01.0f.a3.…|0.0.3.3" style text of a GUID, for logs.
std::string to_string(const WriterGuid& guid);
WriterGuid writer_guid(const eprosima::fastdds::dds::SampleInfo& info);

struct MissionVerdict {
  bool accept = false;
  bool warn = false;   ///< the reason deserves a warning (future stamp, obeyed in spite of one)
  std::string reason;  ///< empty when accepted without remark; names the sender otherwise
};

class MissionGate {
 public:
  explicit MissionGate(double max_future_stamp_s = 1.0) : max_future_ns_(static_cast<std::int64_t>(max_future_stamp_s * 1e9)) {}
  MissionVerdict check(const msg::MissionCommand& m, const WriterGuid& writer, std::int64_t now_wall_ns);
  /// check() of a received sample against the wall clock; logs a refusal or a remark. True: apply it.
  bool admit(const msg::MissionCommand& m, const eprosima::fastdds::dds::SampleInfo& info, spdlog::logger& log);

 private:
  std::int64_t max_future_ns_;
  std::map<WriterGuid, std::uint32_t> last_seq_;
};

class ArmingGuard {
 public:
  /// A TAKEOFF was accepted for this vehicle.
  void on_takeoff() { awaiting_rearm_ = true; }
  /// A velocity command in `mode` arrived: true if it is EMERGENCY and must be obeyed.
  bool obey_emergency_command(msg::Mode mode);

 private:
  bool awaiting_rearm_ = false;
};

}  // namespace flock::dds
