// The leader's guidance near an airframe that cannot get out of the way (core/guidance.hpp, built from a preset by common/flight_setup.hpp).
// Expected values: the issue ("a killed vehicle's airframe gets flown into" must not happen; the
// safety distance is 2·r_coll) and hand computation of the closing-speed limit.
#include "flock/common/flight_setup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace flock::core {
namespace {

config::Preset line_preset() {
  auto preset = config::load_preset("paper-tuned");
  EXPECT_TRUE(preset.has_value());
  config::Preset p = *preset;
  p.scenario.path.kind = "line";
  p.scenario.path.hold_s = 0.0;
  return p;
}

/// Flies the leader on a first-order vehicle (the Tello model's 0.35 s lag) for 20 s at Δt with
/// one airframe hovering 1.5 m ahead on its line, passive or not; returns the closest approach.
double closest_approach_m(bool passive) {
  const config::Preset preset = line_preset();
  auto g = config::make_leader_guidance(preset);
  EXPECT_TRUE(g.has_value());
  core::VehicleState self;
  self.id = 1;
  self.role = core::Role::kLeader;
  const double dt_s = preset.mrf.period_s;
  (*g)->on_resume(self, 0.0);
  const double heading_rad = preset.scenario.path.heading_rad;
  const core::Vec3 airframe_m = 1.5 * core::Vec3(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const std::vector<core::Vec3> passive_m{airframe_m};
  double closest_m = 1e9;
  for (double t = dt_s; t < 20.0; t += dt_s) {
    const auto out = (*g)->step(self, {}, passive ? std::span<const core::Vec3>(passive_m)
                                                  : std::span<const core::Vec3>(), t, dt_s);
    self.velocity_mps += (out.velocity_cmd_mps - self.velocity_mps) * (dt_s / 0.35);
    self.position_m += self.velocity_mps * dt_s;
    self.last_input_mps2 = out.input_mps2;
    closest_m = std::min(closest_m, (airframe_m - self.position_m).norm());
  }
  return closest_m;
}

TEST(LeaderGuidance, StopsShortOfAPassiveAirframeOnItsPath) {
  const double safety_m = 2.0 * line_preset().mrf.collision_radius_m;
  EXPECT_GT(closest_approach_m(true), safety_m);
}

TEST(LeaderGuidance, WithoutThePassiveListItWouldFlyThroughIt) {
  // The same flight with the airframe not reported as passive: the path goes straight through it.
  // This is what the guard prevents, so the first test is not passing by accident.
  EXPECT_LT(closest_approach_m(false), 0.05);
}

}  // namespace
}  // namespace flock::core
