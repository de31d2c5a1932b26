#include "flock/common/failsafe/mode_machine.hpp"

namespace flock::failsafe {

std::string_view to_string(Mode m) {
  switch (m) {
    case Mode::kWaiting: return "WAITING";
    case Mode::kFlocking: return "FLOCKING";
    case Mode::kHold: return "HOLD";
    case Mode::kLanding: return "LANDING";
    case Mode::kLanded: return "LANDED";
    case Mode::kEmergency: return "EMERGENCY";
  }
  return "?";
}

std::string_view to_string(Reason r) {
  switch (r) {
    case Reason::kNone: return "none";
    case Reason::kOperator: return "operator";
    case Reason::kLeaderLost: return "leader-lost";
    case Reason::kPoseLost: return "pose-lost";
    case Reason::kEmergencyStop: return "emergency-stop";
    case Reason::kLinkDegraded: return "link-degraded";
  }
  return "?";
}

std::string_view to_string(Mission m) {
  switch (m) {
    case Mission::kTakeoff: return "TAKEOFF";
    case Mission::kStart: return "START";
    case Mission::kHold: return "HOLD";
    case Mission::kLand: return "LAND";
    case Mission::kEmergencyStop: return "EMERGENCY_STOP";
    case Mission::kJog: return "JOG";
  }
  return "?";
}

ModeMachine::ModeMachine(const config::FailsafeParams& params, bool needs_leader, double landing_s)
    : params_(params), needs_leader_(needs_leader), landing_s_(landing_s) {}

bool ModeMachine::pose_lost(const Freshness& f) const {
  return !f.pose_age_s || *f.pose_age_s > params_.pose_timeout_s;
}

bool ModeMachine::leader_lost(const Freshness& f) const {
  return needs_leader_ && (!f.leader_age_s || *f.leader_age_s > params_.leader_timeout_s);
}

bool ModeMachine::link_degraded(const Freshness& f) const {
  return f.state_loss_fraction && *f.state_loss_fraction > params_.link_hold_loss_fraction;
}

bool ModeMachine::link_recovered(const Freshness& f) const {
  return !f.state_loss_fraction || *f.state_loss_fraction <= params_.link_resume_loss_fraction;
}

void SampleLossWindow::on_sample(std::uint32_t stream, std::uint64_t seq, double now_s) {
  while (!events_.empty() && events_.front().t_s <= now_s - window_s_) events_.pop_front();
  std::uint64_t lost = 0;
  if (auto it = last_.find(stream); it != last_.end()) {
    if (seq == it->second.seq) return;  // a repeat of the latest sample
    if (seq > it->second.seq && now_s - it->second.rx_s <= window_s_) lost = seq - it->second.seq - 1;
  }
  last_[stream] = Last{seq, now_s};
  events_.push_back(Event{now_s, lost});
}

std::optional<double> SampleLossWindow::loss_fraction(double now_s, int min_expected) const {
  std::uint64_t received = 0;
  std::uint64_t lost = 0;
  for (const auto& e : events_) {
    if (e.t_s <= now_s - window_s_) continue;
    ++received;
    lost += e.lost;
  }
  const std::uint64_t expected = received + lost;
  if (expected == 0 || expected < static_cast<std::uint64_t>(min_expected)) return std::nullopt;
  return static_cast<double>(lost) / static_cast<double>(expected);
}

bool ModeMachine::airborne() const {
  return mode_ == Mode::kWaiting || mode_ == Mode::kFlocking || mode_ == Mode::kHold;
}

std::optional<Transition> ModeMachine::go(Mode to, Reason reason, double now_s) {
  if (to == mode_ && reason == reason_) return std::nullopt;
  Transition t{mode_, to, reason};
  mode_ = to;
  reason_ = reason;
  entered_s_ = now_s;
  return t;
}

Action ModeMachine::action() const {
  switch (mode_) {
    case Mode::kWaiting: return Action::kHover;
    case Mode::kFlocking: return Action::kFlock;
    case Mode::kHold:
      return reason_ == Reason::kPoseLost ? Action::kHover : Action::kHoldSeparated;
    case Mode::kLanding:
    case Mode::kLanded: return Action::kLand;
    case Mode::kEmergency: return Action::kMotorsOff;
  }
  return Action::kHover;
}

std::optional<Transition> ModeMachine::on_mission(Mission mission, double now_s,
                                                  const Freshness& fresh) {
  switch (mission) {
    case Mission::kEmergencyStop:
      started_ = false;
      return go(Mode::kEmergency, Reason::kEmergencyStop, now_s);
    case Mission::kTakeoff:
      if (airborne()) return std::nullopt;
      started_ = false;
      return go(Mode::kWaiting, Reason::kNone, now_s);
    case Mission::kLand:
      if (!airborne()) return std::nullopt;
      started_ = false;
      return go(Mode::kLanding, Reason::kOperator, now_s);
    case Mission::kHold:
    case Mission::kJog:
      if (!airborne()) return std::nullopt;
      if (mode_ == Mode::kHold && reason_ == Reason::kPoseLost) {
        resume_mode_ = Mode::kHold;
        resume_reason_ = Reason::kOperator;
        return std::nullopt;
      }
      return go(Mode::kHold, Reason::kOperator, now_s);
    case Mission::kStart:
      if (!airborne()) return std::nullopt;
      started_ = true;
      if (mode_ == Mode::kHold && reason_ == Reason::kPoseLost) {
        resume_mode_ = Mode::kFlocking;
        resume_reason_ = Reason::kNone;
        return std::nullopt;
      }
      if (!fresh.pose_age_s || pose_lost(fresh)) return update(now_s, fresh);
      if (leader_lost(fresh)) return go(Mode::kHold, Reason::kLeaderLost, now_s);
      return go(Mode::kFlocking, Reason::kNone, now_s);
  }
  return std::nullopt;
}

std::optional<Transition> ModeMachine::update(double now_s, const Freshness& fresh) {
  switch (mode_) {
    case Mode::kEmergency:
    case Mode::kLanded:
      return std::nullopt;
    case Mode::kLanding:
      if (now_s - entered_s_ >= landing_s_) return go(Mode::kLanded, reason_, now_s);
      return std::nullopt;
    case Mode::kHold:
      if (reason_ == Reason::kPoseLost) {
        if (!pose_lost(fresh)) {
          const Mode m = resume_mode_;
          const Reason r = resume_reason_;
          go(m, r, now_s);
          auto again = update(now_s, fresh);
          return again ? again : std::optional<Transition>(Transition{Mode::kHold, m, r});
        }
        const double land_after_s = fresh.dds_reconnecting ? params_.reconnect_hold_s : params_.land_after_s;
        if (now_s - entered_s_ >= land_after_s) {
          started_ = false;
          return go(Mode::kLanding, Reason::kPoseLost, now_s);
        }
        return std::nullopt;
      }
      if (reason_ == Reason::kLinkDegraded) {
        if (!fresh.pose_age_s || pose_lost(fresh)) break;  // pose lost: hover first, as anywhere
        if (link_recovered(fresh)) {
          go(Mode::kFlocking, Reason::kNone, now_s);
          auto again = update(now_s, fresh);
          return again ? again : std::optional<Transition>(Transition{Mode::kHold, Mode::kFlocking, Reason::kNone});
        }
        if (now_s - link_hold_s_ >= params_.link_land_after_s) {
          started_ = false;
          return go(Mode::kLanding, Reason::kLinkDegraded, now_s);
        }
        return std::nullopt;
      }
      break;
    case Mode::kWaiting:
    case Mode::kFlocking:
      break;
  }
  if (!fresh.pose_age_s) return std::nullopt;  // never had a pose: nothing to fail over from
  if (pose_lost(fresh)) {
    resume_mode_ = mode_;
    resume_reason_ = reason_;
    return go(Mode::kHold, Reason::kPoseLost, now_s);
  }
  if (mode_ == Mode::kWaiting && started_) {
    return go(leader_lost(fresh) ? Mode::kHold : Mode::kFlocking,
              leader_lost(fresh) ? Reason::kLeaderLost : Reason::kNone, now_s);
  }
  if ((mode_ == Mode::kFlocking || (mode_ == Mode::kHold && reason_ == Reason::kLeaderLost)) &&
      link_degraded(fresh)) {
    link_hold_s_ = now_s;
    return go(Mode::kHold, Reason::kLinkDegraded, now_s);
  }
  if (mode_ == Mode::kFlocking && leader_lost(fresh)) {
    return go(Mode::kHold, Reason::kLeaderLost, now_s);
  }
  if (mode_ == Mode::kHold && reason_ == Reason::kLeaderLost && !leader_lost(fresh)) {
    return go(Mode::kFlocking, Reason::kNone, now_s);
  }
  return std::nullopt;
}

}  // namespace flock::failsafe
