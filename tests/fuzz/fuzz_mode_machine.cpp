// libFuzzer target: the agent's failsafe mode machine driven by an arbitrary script of missions,
// clock steps and sample ages. Invariants (architecture.md "Failsafes"), checked after every
// update(): a vehicle whose own pose is older than pose_timeout_s never runs the controller
// (hover, land or motors off); a follower whose leader is lost never flocks; EMERGENCY is latched
// (only TAKEOFF leaves it); every returned transition starts from the previous mode.
#include "flock/common/dds/mode_machine.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>

namespace {

using flock::dds::Action;
using flock::dds::Mode;

void check(bool condition) {
  if (!condition) std::abort();
}

std::optional<double> age(std::uint8_t b) {
  if (b == 255) return std::nullopt;
  return b * 0.01;  // 0..2.54 s
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const flock::config::FailsafeParams params;
  const bool needs_leader = (data[0] & 1) != 0;
  flock::dds::ModeMachine sut(params, needs_leader, 3.0);
  double now_s = 0.0;
  for (std::size_t i = 1; i + 2 < size; i += 3) {
    const flock::dds::Freshness fresh{age(data[i + 1]), age(data[i + 2])};
    const Mode before = sut.mode();
    const std::uint8_t op = data[i] % 8;
    std::optional<flock::dds::Transition> t;
    if (op < 6) {
      const auto mission = static_cast<flock::dds::Mission>(op);
      t = sut.on_mission(mission, now_s, fresh);
      if (before == Mode::kEmergency && mission != flock::dds::Mission::kTakeoff) check(sut.mode() == Mode::kEmergency);
    } else {
      now_s += (data[i] >> 3) * 0.02;  // 0..0.62 s
    }
    if (t) check(t->from == before && t->to == sut.mode());
    const Mode mid = sut.mode();
    t = sut.update(now_s, fresh);
    if (t) check(t->from == mid && t->to == sut.mode());
    if (mid == Mode::kEmergency) check(sut.mode() == Mode::kEmergency);
    const Action a = sut.action();
    if (fresh.pose_age_s && *fresh.pose_age_s > params.pose_timeout_s)
      check(a == Action::kHover || a == Action::kLand || a == Action::kMotorsOff);
    const bool leader_lost = !fresh.leader_age_s || *fresh.leader_age_s > params.leader_timeout_s;
    if (needs_leader && leader_lost) check(a != Action::kFlock);
  }
  return 0;
}
