// libFuzzer target: the agent's failsafe mode machine driven by an arbitrary script of missions,
// clock steps and sample ages. Invariants (architecture.md "Failsafes"), checked after every
// update(): a vehicle whose own pose is older than pose_timeout_s never runs the controller
// (hover, land or motors off); a follower whose leader is lost never flocks; EMERGENCY is latched
// (only TAKEOFF leaves it); every returned transition ends in the mode the machine is in.
// (A transition may name an intermediate from-mode: HOLD(pose) -> FLOCKING -> HOLD(leader) in one
// update() is reported as FLOCKING -> HOLD.)
#include "flock/common/failsafe/mode_machine.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>

namespace {

using flock::failsafe::Action;
using flock::failsafe::Mode;

void check(bool condition) {
  if (!condition) std::abort();
}

/// 255: nothing received yet; once a stream has had a sample, 255 means a 10 s old one (a node
/// never forgets that it had a sample).
std::optional<double> age(std::uint8_t b, bool& seen) {
  if (b != 255) {
    seen = true;
    return b * 0.01;  // 0..2.54 s
  }
  if (seen) return 10.0;
  return std::nullopt;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const flock::config::FailsafeParams params;
  const bool needs_leader = (data[0] & 1) != 0;
  flock::failsafe::ModeMachine sut(params, needs_leader, 3.0);
  double now_s = 0.0;
  bool pose_seen = false;
  bool leader_seen = false;
  for (std::size_t i = 1; i + 2 < size; i += 3) {
    const flock::failsafe::Freshness fresh{age(data[i + 1], pose_seen), age(data[i + 2], leader_seen)};
    const Mode before = sut.mode();
    const std::uint8_t op = data[i] % 8;
    std::optional<flock::failsafe::Transition> t;
    if (op < 6) {
      const auto mission = static_cast<flock::failsafe::Mission>(op);
      t = sut.on_mission(mission, now_s, fresh);
      if (before == Mode::kEmergency && mission != flock::failsafe::Mission::kTakeoff) check(sut.mode() == Mode::kEmergency);
    } else {
      now_s += (data[i] >> 3) * 0.02;  // 0..0.62 s
    }
    if (t) check(t->to == sut.mode());
    const Mode mid = sut.mode();
    t = sut.update(now_s, fresh);
    if (t) check(t->to == sut.mode());
    if (mid == Mode::kEmergency) check(sut.mode() == Mode::kEmergency);
    const Action a = sut.action();
    if (fresh.pose_age_s && *fresh.pose_age_s > params.pose_timeout_s)
      check(a == Action::kHover || a == Action::kLand || a == Action::kMotorsOff);
    const bool leader_lost = !fresh.leader_age_s || *fresh.leader_age_s > params.leader_timeout_s;
    if (needs_leader && leader_lost) check(a != Action::kFlock);
  }
  return 0;
}
