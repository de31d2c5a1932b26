#pragma once
// TelloEmulator: the drone side of the Tello SDK as a clock-free state machine, for the virtual
// lab (a simulated vehicle behind a Tello UDP endpoint) and for tests. It ignores everything but
// `command` until SDK mode is on, answers takeoff/land after takeoff_s/land_s, takes `rc` without
// a reply, turns rc percentages back into a world velocity with the drone's yaw (the inverse of
// map_world_velocity_to_rc), and lands by itself after auto_land_after_s without any command,
// like a real Tello. No sockets, no clock.

#include "flock/tello/rc_mapping.hpp"
#include "flock/tello/state.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace flock::tello {

struct TelloEmulatorParams {
  double takeoff_s = 2.0;            ///< `takeoff` -> `ok` and flying after this long
  double land_s = 2.0;
  double auto_land_after_s = 15.0;   ///< the Tello's own safety timeout
  double yaw_full_scale_deg_s = 100.0;
  int battery_pct = 87;
};

enum class EmulatedFlight { landed, taking_off, flying, landing, motors_off };

struct EmulatorReply {
  std::string text;
  double due_s = 0.0;
};

class TelloEmulator {
 public:
  explicit TelloEmulator(TelloEmulatorParams params = {}) : params_(params) {}

  /// One command datagram; the reply (if any) and when to send it.
  [[nodiscard]] std::optional<EmulatorReply> handle(std::string_view command, double now_s);
  /// Completes takeoff/landing and applies the auto-land timeout.
  void tick(double now_s);

  [[nodiscard]] bool sdk_mode() const { return sdk_mode_; }
  [[nodiscard]] EmulatedFlight flight() const { return flight_; }
  [[nodiscard]] bool airborne() const {
    return flight_ == EmulatedFlight::flying || flight_ == EmulatedFlight::taking_off ||
           flight_ == EmulatedFlight::landing;
  }
  [[nodiscard]] int speed_cm_s() const { return speed_cm_s_; }
  /// The rc in force (zero unless flying).
  [[nodiscard]] RcCommand rc() const { return flight_ == EmulatedFlight::flying ? rc_ : kRcHover; }
  /// The commanded world velocity for a drone with this ENU yaw.
  [[nodiscard]] WorldVelocity world_velocity(double yaw_enu_rad) const;
  [[nodiscard]] std::size_t auto_landings() const { return auto_landings_; }
  /// Every `takeoff` heard in SDK mode, refused ones (already airborne) included.
  [[nodiscard]] std::size_t takeoffs_heard() const { return takeoffs_heard_; }
  [[nodiscard]] std::optional<double> last_command_s() const { return last_command_s_; }
  /// Datagrams heard before `command` (ignored: out of the SDK's protocol).
  [[nodiscard]] std::size_t ignored_before_command() const { return ignored_before_command_; }

 private:
  TelloEmulatorParams params_;
  bool sdk_mode_ = false;
  EmulatedFlight flight_ = EmulatedFlight::landed;
  double transition_done_s_ = 0.0;
  int speed_cm_s_ = 100;
  RcCommand rc_{};
  std::optional<double> last_command_s_;
  std::size_t auto_landings_ = 0;
  std::size_t takeoffs_heard_ = 0;
  std::size_t ignored_before_command_ = 0;
};

/// The SDK 1.3 state string (`;\r\n` terminated); with a mission pad the 2.0 keys come first.
[[nodiscard]] std::string format_state(const TelloState& state);

}  // namespace flock::tello
