#pragma once
// TelloBridgeNode: DDS "velocity_command" / "mission_command" -> Tello SDK over UDP, and Tello
// state -> DDS "vehicle_status". It reads "pose" only for each drone's yaw (ENU, from mocap),
// which the world-frame velocity needs to become body-frame rc. A command whose vehicle has no
// fresh pose hovers. Velocity commands in MODE_LANDING / MODE_EMERGENCY become `land` /
// `emergency`; mission TAKEOFF / LAND / EMERGENCY_STOP map one to one. The TelloLink watchdog
// (hover, then land) covers a silent agent. DDS callbacks only queue samples; the loop on the
// caller's thread owns the driver. On stop it sends `land` to drones it saw take off. Missions
// pass MissionGate in the listener (EMERGENCY_STOP always; the rest ordered per writer; a far
// future stamp refused); the mission reader is VOLATILE, so a restarted bridge never replays the
// topic's history (an old TAKEOFF). After a TAKEOFF, EMERGENCY commands still in flight are
// ignored (ArmingGuard). A velocity command that fails validation makes its drone hover.
// Lifecycle (issue 9): create() starts the handshake (`command`, the first datagram a drone hears;
// `rc 0 0 0 0` right after its `ok`) before it touches DDS, so a restarted bridge stops a stale rc
// as soon as the drone answers; a HoverWatchdog thread hovers every drone that acknowledged
// `command` when the loop stalls for stall_hover_s; under systemd the loop feeds WatchdogSec
// (sd_notify WATCHDOG=1). Poses are kept for this bridge's drones only (valid samples), and the
// inbox holds at most kMaxInbox samples (the oldest velocity command goes first; dropped ones
// are counted and logged).

#include "flock/common/config.hpp"
#include "flock/common/app/logging.hpp"
#include "flock/common/dds/mission_gate.hpp"
#include "flock/common/dds/participant.hpp"
#include "flock/common/app/run_shell.hpp"
#include "flock/common/dds/validation.hpp"
#include "flock/tello/hover_watchdog.hpp"
#include "flock/tello/tello_driver.hpp"

#include <deque>
#include <expected>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <variant>

namespace flock::tellonode {

struct TelloBridgeOptions {
  tello::TelloDriverConfig driver;
  double pose_timeout_s = 0.5;    ///< yaw older than this: hover instead of flying blind
  double link_timeout_s = 2.0;    ///< no reply or state this long: link_ok false
  double status_period_s = 0.5;
  double shutdown_flush_s = 0.3;  ///< time given to the final `land` datagrams on stop
  double stall_hover_s = 0.3;     ///< the loop silent this long: the watchdog thread hovers every drone
};

class TelloBridgeNode {
 public:
  static std::expected<std::unique_ptr<TelloBridgeNode>, std::string> create(const dds::ParticipantOptions& dds,
                                                                            const config::Preset& preset,
                                                                            TelloBridgeOptions options);
  int run(app::StopSignal& stop);
  /// The participant (and so every DDS callback) goes first: they use the mutex and the inbox.
  ~TelloBridgeNode();
  TelloBridgeNode(const TelloBridgeNode&) = delete;
  TelloBridgeNode& operator=(const TelloBridgeNode&) = delete;
  static constexpr std::size_t kMaxInbox = 1024;

 private:
  struct PoseYaw {
    double yaw_enu_rad = 0.0;
    double received_s = 0.0;
  };
  struct Vehicle {
    bool land_requested = false;
    bool emergency_latched = false;
    std::uint32_t commands = 0;
    dds::ArmingGuard arming;
  };
  using Inbox = std::variant<msg::VelocityCommand, msg::MissionCommand>;

  TelloBridgeNode(TelloBridgeOptions options, tello::TelloDriver driver);
  void apply(const msg::VelocityCommand& c, double now_s);
  void apply(const msg::MissionCommand& m, double now_s);
  void log_events();
  /// Arms the HoverWatchdog for every drone that acknowledged `command` (before that it hovers none).
  void arm_watchdog();
  void publish_status(double now_s);
  void shutdown();
  void enqueue(Inbox item);
  void enqueue_locked(Inbox item);  ///< mutex_ held

  TelloBridgeOptions options_;
  tello::TelloDriver driver_;
  std::shared_ptr<spdlog::logger> log_;
  app::RateLimiter limiter_{std::chrono::milliseconds(2000)};
  dds::ValidationLimits limits_;
  std::unique_ptr<dds::RejectLog> rejects_;
  std::unique_ptr<dds::Participant> participant_;
  dds::Writer<msg::VehicleStatus> status_writer_;
  std::mutex mutex_;
  std::deque<Inbox> inbox_;
  std::map<std::uint32_t, PoseYaw> yaw_;
  std::map<int, Vehicle> vehicles_;
  double last_status_s_ = 0.0;
  dds::MissionGate mission_gate_;  ///< used under mutex_, in the listener
  std::set<std::uint32_t> own_ids_;  ///< fixed in create(): read by the DDS callbacks without a lock
  std::uint64_t inbox_dropped_ = 0;  ///< under mutex_
  std::uint64_t inbox_dropped_logged_ = 0;
  std::unique_ptr<tello::HoverWatchdog> watchdog_;
};

}  // namespace flock::tellonode
