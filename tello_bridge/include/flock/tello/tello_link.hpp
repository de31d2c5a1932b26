#pragma once
// TelloLink: the command-side protocol of one Tello as a clock-free state machine. Time is an
// argument (seconds on any monotonic clock); outgoing command strings and events are queued for
// the caller to send and log. No sockets, no threads, no logging.
//
// Contract:
// - start() sends `command` (SDK mode) first, with retries. No datagram goes to the drone before
//   `command` (the Tello SDK 2.0: the drone enters SDK mode on `command`, anything before it is
//   out of protocol), and no rc before the drone acknowledged it: a drone not in SDK mode is not
//   flying under our control and has nothing to hover. Right after `command` is acknowledged
//   `rc 0 0 0 0` (a drone still in SDK mode from a bridge that died stops flying its last rc),
//   then `speed <speed_cm_s>` so rc percentages have a known scale; then the link is ready. A
//   failed handshake is retried after a backoff. The hover is sent only while the drone may be
//   airborne (flying, or unknown after a restart).
// - Commands that expect a reply (command, speed, takeoff, land, emergency) go one at a time,
//   at least min_command_interval_s apart; each waits for `ok` up to its timeout and is re-sent
//   up to max_attempts times. Any other reply (`error …`, `unknown command: …`) is surfaced as
//   an event and ends the command (no retry). `emergency` jumps the queue and is sent at once;
//   requested before the first `command` went out, it waits for it and follows it at once.
//   A takeoff while flying, a land while landed and a mission already queued are ignored, so
//   repeated mission samples (heartbeats) are harmless.
// - `rc` (no reply) is rate-limited to one per rc_min_interval_s and is sent only while the
//   drone may be airborne (flying, or unknown after a restart) and no reply is awaited.
//   The current rc is re-sent every rc_resend_period_s so the Tello's 15 s auto-land never
//   fires during a hold.
// - Watchdog: no set_rc() for hover_after_s -> the current rc becomes `rc 0 0 0 0`; none for
//   land_after_s -> `land`, once per silence.
#include "flock/tello/rc_mapping.hpp"

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace flock::tello {

struct TelloLinkParams {
  int speed_cm_s = 100;                 ///< sent with `speed` after the handshake, 10..100
  double handshake_timeout_s = 1.0;     ///< per `command` attempt
  double handshake_backoff_s = 2.0;     ///< after max_attempts failed handshakes
  double reply_timeout_s = 7.0;         ///< `speed`, other replied commands
  double takeoff_timeout_s = 20.0;
  double land_timeout_s = 20.0;
  double emergency_timeout_s = 0.5;
  int max_attempts = 3;
  double min_command_interval_s = 0.1;  ///< between commands that expect a reply
  double rc_min_interval_s = 0.05;      ///< rate limit: at most 20 rc per second
  double rc_resend_period_s = 1.0;      ///< keep-alive; far below the 15 s auto-land
  double hover_after_s = 0.25;          ///< no velocity command this long: rc 0 0 0 0
  double land_after_s = 5.0;            ///< no velocity command this long: land
};

enum class Mission { takeoff, land, emergency };
enum class LinkPhase { handshaking, configuring, ready, failed };
enum class FlightState { unknown, landed, taking_off, flying, landing };

enum class LinkEventKind {
  handshake_ok,
  handshake_failed,
  speed_set,
  command_ok,
  command_error,    ///< a reply other than ok; detail holds it verbatim
  command_timeout,  ///< no reply after max_attempts
  watchdog_hover,
  watchdog_land,
  unexpected_reply, ///< a reply with no command awaiting one
};

struct LinkEvent {
  LinkEventKind kind = LinkEventKind::command_ok;
  std::string command;  ///< the command concerned, if any
  std::string detail;   ///< the reply text, if any
  double time_s = 0.0;
};

[[nodiscard]] std::string_view to_string(Mission mission);
[[nodiscard]] std::string_view to_string(LinkEventKind kind);
[[nodiscard]] std::string_view to_string(FlightState state);
[[nodiscard]] std::string_view to_string(LinkPhase phase);

class TelloLink {
 public:
  explicit TelloLink(TelloLinkParams params = {});

  /// Begins (or restarts) the handshake.
  void start(double now_s);
  void request(Mission mission, double now_s);
  /// A fresh velocity command (already mapped to rc); feeds the watchdog.
  void set_rc(const RcCommand& rc, double now_s);
  void on_reply(std::string_view reply, double now_s);
  void tick(double now_s);

  [[nodiscard]] std::vector<std::string> take_outgoing();
  [[nodiscard]] std::vector<LinkEvent> take_events();

  [[nodiscard]] LinkPhase phase() const { return phase_; }
  [[nodiscard]] FlightState flight() const { return flight_; }
  [[nodiscard]] const RcCommand& current_rc() const { return current_rc_; }
  [[nodiscard]] bool awaiting_reply() const { return in_flight_.has_value(); }
  /// The drone acknowledged `command` at least once: it is in SDK mode (until it reboots) and
  /// heeds rc, so a hover (HoverWatchdog) means something to it.
  [[nodiscard]] bool command_acknowledged() const { return command_acknowledged_; }
  [[nodiscard]] std::optional<double> last_send_s() const { return last_send_s_; }
  [[nodiscard]] const TelloLinkParams& params() const { return params_; }

 private:
  enum class Kind { handshake, speed, mission };
  struct Pending {
    Kind kind = Kind::mission;
    std::string text;
    std::optional<Mission> mission;
    double timeout_s = 0.0;
    int attempts = 0;
    double sent_s = 0.0;
  };

  void pump(double now_s);
  void send(std::string text, double now_s);
  void send_hover(double now_s);
  void send_replied(Pending pending, double now_s);
  void send_emergency(double now_s);
  void complete(bool ok, std::string_view reply, double now_s);
  void emit(LinkEventKind kind, std::string command, std::string detail, double now_s);
  [[nodiscard]] Pending make_mission(Mission mission) const;
  [[nodiscard]] bool may_be_airborne() const;

  TelloLinkParams params_;
  LinkPhase phase_ = LinkPhase::failed;
  FlightState flight_ = FlightState::unknown;
  FlightState flight_before_takeoff_ = FlightState::unknown;
  bool started_ = false;
  bool command_sent_ = false;          ///< `command` went out at least once
  bool command_acknowledged_ = false;  ///< and was answered `ok` at least once
  bool emergency_pending_ = false;     ///< requested before the first `command` went out
  std::optional<Pending> in_flight_;
  std::deque<Pending> queue_;
  std::optional<double> last_replied_send_s_;
  std::optional<double> last_send_s_;
  double next_handshake_s_ = 0.0;

  RcCommand current_rc_{};
  bool rc_dirty_ = false;
  std::optional<double> last_rc_send_s_;
  double last_velocity_s_ = 0.0;  ///< or the time the link became ready
  bool hover_applied_ = false;
  bool land_issued_ = false;

  std::vector<std::string> outgoing_;
  std::vector<LinkEvent> events_;
};

}  // namespace flock::tello
