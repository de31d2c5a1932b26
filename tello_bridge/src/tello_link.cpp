#include "flock/tello/tello_link.hpp"

#include <algorithm>
#include <utility>

namespace flock::tello {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n' || s.back() == ' ' || s.back() == '\0')) {
    s.remove_suffix(1);
  }
  while (!s.empty() && (s.front() == ' ' || s.front() == '\r' || s.front() == '\n')) s.remove_prefix(1);
  return s;
}

}  // namespace

std::string_view to_string(Mission mission) {
  switch (mission) {
    case Mission::takeoff: return "takeoff";
    case Mission::land: return "land";
    case Mission::emergency: return "emergency";
  }
  return "?";
}

std::string_view to_string(LinkEventKind kind) {
  switch (kind) {
    case LinkEventKind::handshake_ok: return "handshake_ok";
    case LinkEventKind::handshake_failed: return "handshake_failed";
    case LinkEventKind::speed_set: return "speed_set";
    case LinkEventKind::command_ok: return "command_ok";
    case LinkEventKind::command_error: return "command_error";
    case LinkEventKind::command_timeout: return "command_timeout";
    case LinkEventKind::watchdog_hover: return "watchdog_hover";
    case LinkEventKind::watchdog_land: return "watchdog_land";
    case LinkEventKind::unexpected_reply: return "unexpected_reply";
  }
  return "?";
}

std::string_view to_string(FlightState state) {
  switch (state) {
    case FlightState::unknown: return "unknown";
    case FlightState::landed: return "landed";
    case FlightState::taking_off: return "taking_off";
    case FlightState::flying: return "flying";
    case FlightState::landing: return "landing";
  }
  return "?";
}

std::string_view to_string(LinkPhase phase) {
  switch (phase) {
    case LinkPhase::handshaking: return "handshaking";
    case LinkPhase::configuring: return "configuring";
    case LinkPhase::ready: return "ready";
    case LinkPhase::failed: return "failed";
  }
  return "?";
}

TelloLink::TelloLink(TelloLinkParams params) : params_(params) {
  params_.speed_cm_s = std::clamp(params_.speed_cm_s, kMinSpeedCmS, kMaxSpeedCmS);
  params_.max_attempts = std::max(params_.max_attempts, 1);
}

void TelloLink::start(double now_s) {
  started_ = true;
  in_flight_.reset();
  phase_ = LinkPhase::failed;
  next_handshake_s_ = now_s;
  pump(now_s);  // `command` first: the hover waits for its `ok` (complete())
}

void TelloLink::send_hover(double now_s) {
  current_rc_ = kRcHover;
  rc_dirty_ = false;
  send(format_rc(kRcHover), now_s);
  last_rc_send_s_ = now_s;
}

TelloLink::Pending TelloLink::make_mission(Mission mission) const {
  Pending p;
  p.kind = Kind::mission;
  p.mission = mission;
  p.text = std::string(to_string(mission));
  switch (mission) {
    case Mission::takeoff: p.timeout_s = params_.takeoff_timeout_s; break;
    case Mission::land: p.timeout_s = params_.land_timeout_s; break;
    case Mission::emergency: p.timeout_s = params_.emergency_timeout_s; break;
  }
  return p;
}

void TelloLink::request(Mission mission, double now_s) {
  if (mission == Mission::emergency) {
    std::erase_if(queue_, [](const Pending& p) { return p.kind == Kind::mission; });
    flight_ = FlightState::landed;
    if (command_sent_) {
      send_emergency(now_s);
    } else {
      emergency_pending_ = true;  // pump() sends it right after the first `command`
    }
    pump(now_s);
    return;
  }
  const bool redundant =
      (mission == Mission::takeoff && (flight_ == FlightState::flying || flight_ == FlightState::taking_off)) ||
      (mission == Mission::land && (flight_ == FlightState::landed || flight_ == FlightState::landing));
  const bool queued = std::any_of(queue_.begin(), queue_.end(),
                                  [&](const Pending& p) { return p.kind == Kind::mission && p.mission == mission; });
  if (redundant || queued) {
    pump(now_s);
    return;
  }
  queue_.push_back(make_mission(mission));
  pump(now_s);
}

void TelloLink::set_rc(const RcCommand& rc, double now_s) {
  last_velocity_s_ = now_s;
  hover_applied_ = false;
  land_issued_ = false;
  if (rc != current_rc_) {
    current_rc_ = rc;
    rc_dirty_ = true;
  }
  pump(now_s);
}

void TelloLink::on_reply(std::string_view reply, double now_s) {
  const std::string_view text = trim(reply);
  if (!in_flight_) {
    emit(LinkEventKind::unexpected_reply, "", std::string(text), now_s);
    pump(now_s);
    return;
  }
  complete(text == "ok", text, now_s);
  pump(now_s);
}

void TelloLink::tick(double now_s) { pump(now_s); }

std::vector<std::string> TelloLink::take_outgoing() { return std::exchange(outgoing_, {}); }
std::vector<LinkEvent> TelloLink::take_events() { return std::exchange(events_, {}); }

void TelloLink::emit(LinkEventKind kind, std::string command, std::string detail, double now_s) {
  events_.push_back(LinkEvent{kind, std::move(command), std::move(detail), now_s});
}

void TelloLink::send(std::string text, double now_s) {
  outgoing_.push_back(std::move(text));
  last_send_s_ = now_s;
}

void TelloLink::send_replied(Pending pending, double now_s) {
  ++pending.attempts;
  pending.sent_s = now_s;
  send(pending.text, now_s);
  last_replied_send_s_ = now_s;
  if (pending.kind == Kind::handshake) command_sent_ = true;
  if (pending.kind == Kind::mission && pending.mission == Mission::takeoff && flight_ != FlightState::taking_off) {
    flight_before_takeoff_ = flight_;
    flight_ = FlightState::taking_off;
  }
  if (pending.kind == Kind::mission && pending.mission == Mission::land) flight_ = FlightState::landing;
  in_flight_ = std::move(pending);
}

void TelloLink::send_emergency(double now_s) {
  if (in_flight_ && in_flight_->kind == Kind::speed) queue_.push_front(std::move(*in_flight_));
  in_flight_.reset();  // a handshake in flight is started again after it (pump)
  send_replied(make_mission(Mission::emergency), now_s);
}

void TelloLink::complete(bool ok, std::string_view reply, double now_s) {
  Pending done = std::move(*in_flight_);
  in_flight_.reset();
  switch (done.kind) {
    case Kind::handshake:
      if (ok) {
        command_acknowledged_ = true;
        emit(LinkEventKind::handshake_ok, done.text, std::string(reply), now_s);
        if (may_be_airborne()) send_hover(now_s);  // SDK mode is on now: the rc is heard for sure
        phase_ = LinkPhase::configuring;
        Pending speed;
        speed.kind = Kind::speed;
        speed.text = "speed " + std::to_string(params_.speed_cm_s);
        speed.timeout_s = params_.reply_timeout_s;
        queue_.push_front(std::move(speed));
      } else {
        emit(LinkEventKind::command_error, done.text, std::string(reply), now_s);
        emit(LinkEventKind::handshake_failed, done.text, std::string(reply), now_s);
        phase_ = LinkPhase::failed;
        next_handshake_s_ = now_s + params_.handshake_backoff_s;
      }
      return;
    case Kind::speed:
      emit(ok ? LinkEventKind::speed_set : LinkEventKind::command_error, done.text, std::string(reply), now_s);
      phase_ = LinkPhase::ready;
      last_velocity_s_ = now_s;
      return;
    case Kind::mission:
      emit(ok ? LinkEventKind::command_ok : LinkEventKind::command_error, done.text, std::string(reply), now_s);
      if (done.mission == Mission::takeoff) {
        // A refused takeoff leaves a drone of unknown state (after a restart) unknown: it may fly.
        flight_ = ok ? FlightState::flying
                     : (flight_before_takeoff_ == FlightState::unknown ? FlightState::unknown : FlightState::landed);
        if (ok) {
          current_rc_ = kRcHover;
          rc_dirty_ = true;
          last_velocity_s_ = now_s;
          hover_applied_ = false;
          land_issued_ = false;
        }
      } else if (done.mission == Mission::land) {
        flight_ = ok ? FlightState::landed : FlightState::unknown;
      }
      return;
  }
}

bool TelloLink::may_be_airborne() const {
  return flight_ == FlightState::flying || flight_ == FlightState::unknown;
}

void TelloLink::pump(double now_s) {
  if (!started_) return;

  if (in_flight_ && now_s - in_flight_->sent_s >= in_flight_->timeout_s) {
    if (in_flight_->attempts < params_.max_attempts) {
      Pending again = std::move(*in_flight_);
      in_flight_.reset();
      send_replied(std::move(again), now_s);
    } else {
      Pending lost = std::move(*in_flight_);
      in_flight_.reset();
      if (lost.kind == Kind::handshake) {
        emit(LinkEventKind::handshake_failed, lost.text, "no reply", now_s);
        phase_ = LinkPhase::failed;
        next_handshake_s_ = now_s + params_.handshake_backoff_s;
      } else {
        emit(LinkEventKind::command_timeout, lost.text, "no reply", now_s);
        if (lost.kind == Kind::speed) {
          phase_ = LinkPhase::ready;
          last_velocity_s_ = now_s;
        }
        if (lost.mission == Mission::takeoff || lost.mission == Mission::land) flight_ = FlightState::unknown;
      }
    }
  }

  if (!in_flight_ && phase_ == LinkPhase::handshaking) {
    phase_ = LinkPhase::failed;  // the handshake was displaced (by an emergency): start it again
    next_handshake_s_ = now_s;
  }
  if (!in_flight_ && phase_ == LinkPhase::failed && now_s >= next_handshake_s_) {
    phase_ = LinkPhase::handshaking;
    Pending hs;
    hs.kind = Kind::handshake;
    hs.text = "command";
    hs.timeout_s = params_.handshake_timeout_s;
    send_replied(std::move(hs), now_s);
  }
  if (emergency_pending_ && command_sent_) {
    emergency_pending_ = false;
    send_emergency(now_s);
  }

  const bool spaced = !last_replied_send_s_ || now_s - *last_replied_send_s_ >= params_.min_command_interval_s;
  if (!in_flight_ && spaced && !queue_.empty()) {
    const bool speed_next = queue_.front().kind == Kind::speed;
    if ((phase_ == LinkPhase::configuring && speed_next) || phase_ == LinkPhase::ready) {
      Pending next = std::move(queue_.front());
      queue_.pop_front();
      send_replied(std::move(next), now_s);
    }
  }

  if (phase_ != LinkPhase::ready || in_flight_ || !queue_.empty()) return;

  if (may_be_airborne()) {
    const double silence_s = now_s - last_velocity_s_;
    if (silence_s >= params_.hover_after_s && !hover_applied_) {
      hover_applied_ = true;
      if (current_rc_ != kRcHover) {
        current_rc_ = kRcHover;
        rc_dirty_ = true;
      }
      emit(LinkEventKind::watchdog_hover, "rc 0 0 0 0", "", now_s);
    }
    if (silence_s >= params_.land_after_s && !land_issued_) {
      land_issued_ = true;
      emit(LinkEventKind::watchdog_land, "land", "", now_s);
      queue_.push_back(make_mission(Mission::land));
      if (spaced) {
        Pending next = std::move(queue_.front());
        queue_.pop_front();
        send_replied(std::move(next), now_s);
      }
      return;
    }
    const double since_rc = last_rc_send_s_ ? now_s - *last_rc_send_s_ : 1e300;
    if ((rc_dirty_ && since_rc >= params_.rc_min_interval_s) || since_rc >= params_.rc_resend_period_s) {
      send(format_rc(current_rc_), now_s);
      last_rc_send_s_ = now_s;
      rc_dirty_ = false;
    }
  }
}

}  // namespace flock::tello
