#pragma once
// The agent's failsafe mode machine (architecture.md, "Failsafes"):
//   WAITING --START--> FLOCKING --leader lost--> HOLD(leader) --leader back--> FLOCKING
//   any airborne mode --own pose lost--> HOLD(pose) --pose back--> previous mode
//                                         HOLD(pose) --land_after_s--> LANDING --landing_s--> LANDED
//   HOLD / LAND missions --> HOLD(operator) / LANDING(operator); START resumes from HOLD(operator)
//   EMERGENCY_STOP --> EMERGENCY (latched; only TAKEOFF re-arms, into WAITING)
//   FLOCKING / HOLD(leader) --state loss > link_hold_loss_fraction--> HOLD(link-degraded)
//     --loss <= link_resume_loss_fraction--> FLOCKING;  --link_land_after_s--> LANDING(link-degraded)
// Pure and clock-free: every call takes the current time in seconds (any monotonic origin) and the
// ages of the latest samples; it never reads a clock, logs or does I/O. It decides the mode and the
// action the node must command; the node does the DDS and the control.

#include "flock/common/config.hpp"

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string_view>

namespace flock::failsafe {

enum class Mode { kWaiting, kFlocking, kHold, kLanding, kLanded, kEmergency };
enum class Reason { kNone, kOperator, kLeaderLost, kPoseLost, kEmergencyStop, kLinkDegraded };
enum class Mission { kTakeoff, kStart, kHold, kLand, kEmergencyStop, kJog };

/// What the node commands in the current mode.
enum class Action {
  kHover,          ///< zero velocity
  kFlock,          ///< run the controller with the leader
  kHoldSeparated,  ///< run the controller without the leader (keep separation, no travel)
  kLand,           ///< descend in place
  kMotorsOff,      ///< emergency: zero everything, motors off
};

std::string_view to_string(Mode m);
std::string_view to_string(Reason r);
std::string_view to_string(Mission m);

struct Transition {
  Mode from;
  Mode to;
  Reason reason;
};

/// Ages of the latest samples at `now_s`; nullopt = never received.
struct Freshness {
  std::optional<double> pose_age_s;
  std::optional<double> leader_age_s;
  /// Fraction of the other vehicles' state samples lost recently (SampleLossWindow); nullopt =
  /// too few samples expected to tell.
  std::optional<double> state_loss_fraction = std::nullopt;
  /// This process re-created its DDS participant since the latest own pose (a stalled secure
  /// handshake healed): a pose lost meanwhile holds for reconnect_hold_s, not land_after_s.
  bool dds_reconnecting = false;
};

/// The fraction of samples lost over a sliding window, from the senders' sequence numbers: a
/// sample of stream `stream` with sequence `seq` after `last` means seq - last - 1 were lost. A
/// sequence that does not increase (a restarted sender), or a silence longer than the window (a
/// sender that was gone, not a lossy link), starts the stream afresh without counting a loss.
class SampleLossWindow {
 public:
  explicit SampleLossWindow(double window_s) : window_s_(window_s) {}
  void on_sample(std::uint32_t stream, std::uint64_t seq, double now_s);
  /// Forgets a stream that stopped on purpose (a vehicle out of the spatial block): its next
  /// sample starts it afresh instead of counting the gap as lost.
  void forget(std::uint32_t stream) { last_.erase(stream); }
  /// lost / (lost + received) over (now_s - window_s, now_s]; nullopt below `min_expected` samples.
  std::optional<double> loss_fraction(double now_s, int min_expected = 20) const;

 private:
  struct Last {
    std::uint64_t seq;
    double rx_s;
  };
  struct Event {
    double t_s;
    std::uint64_t lost;
  };
  double window_s_;
  std::map<std::uint32_t, Last> last_;
  std::deque<Event> events_;
};

class ModeMachine {
 public:
  /// `needs_leader`: false for the leader itself. `landing_s`: LANDING → LANDED after this long.
  ModeMachine(const config::FailsafeParams& params, bool needs_leader, double landing_s = 3.0);

  std::optional<Transition> on_mission(Mission mission, double now_s, const Freshness& fresh);
  /// Time-driven checks (pose and leader timeouts, landing); call every control period.
  std::optional<Transition> update(double now_s, const Freshness& fresh);

  Mode mode() const { return mode_; }
  Reason reason() const { return reason_; }
  Action action() const;
  bool started() const { return started_; }
  /// When the latest HOLD (link-degraded) began (the `now_s` of that update).
  double link_hold_since_s() const { return link_hold_s_; }

 private:
  std::optional<Transition> go(Mode to, Reason reason, double now_s);
  bool pose_lost(const Freshness& f) const;
  bool leader_lost(const Freshness& f) const;
  bool link_degraded(const Freshness& f) const;
  bool link_recovered(const Freshness& f) const;
  bool airborne() const;

  config::FailsafeParams params_;
  bool needs_leader_;
  double landing_s_;
  Mode mode_ = Mode::kWaiting;
  Reason reason_ = Reason::kNone;
  bool started_ = false;
  double entered_s_ = 0.0;
  double link_hold_s_ = 0.0;  ///< when HOLD (link-degraded) began; a pose-lost blip inside it does not restart it
  Mode resume_mode_ = Mode::kWaiting;
  Reason resume_reason_ = Reason::kNone;
};

}  // namespace flock::failsafe
