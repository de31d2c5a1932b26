#pragma once
// A preset turned into the pieces that fly: the controller by name, each vehicle's guidance
// (core/guidance.hpp) and the seeded start positions. The one place that maps preset values onto
// core's parameters, shared by flock-agent, flock-leader, flock-sim and flock-experiment.

#include "flock/common/config.hpp"
#include "flock/core/controller.hpp"
#include "flock/core/guidance.hpp"

#include <expected>
#include <memory>
#include <string>
#include <vector>

namespace flock::config {

/// The leader's pull toward its reference position (1/s), for flock-leader and the runner alike.
inline constexpr double kLeaderPositionGain_per_s = 1.0;

/// The controller `name` ("mrf", "vasarhelyi", "olfati-saber"; empty: the preset's), validated.
std::expected<std::unique_ptr<core::Controller>, std::string> make_controller(const Preset& preset,
                                                                               const std::string& name);

/// The preset's neighbour rule (k, sensing radius, leader within k), for every controller.
core::FollowerGuidanceParams follower_guidance_params(const Preset& preset);

/// A follower's guidance: the controller `name` on the preset's neighbour rule.
std::expected<std::unique_ptr<core::Guidance>, std::string> make_follower_guidance(const Preset& preset,
                                                                                   const std::string& name);

/// The leader's guidance on the preset's path, cut to the preset's v_max, with the command lead of
/// the swarm. Toward a passive airframe it stops closing in 10 cm beyond the collision distance
/// 2·r_coll and approaches at most at (gap beyond that)/1 s: at 0.2 m/s that starts 0.2 m further
/// out, which covers the Tello model's 0.3 s delay + 0.35 s lag (about 0.13 m at 0.2 m/s).
std::expected<std::unique_ptr<core::Guidance>, std::string> make_leader_guidance(const Preset& preset);

/// Seeded start positions: leader (id 1) at the path start, followers uniformly in a square of
/// init_box_m around it with at least init_min_spacing_m between any two vehicles.
/// The width of the square the followers start in: scenario.init_box_m, widened (unless the
/// scenario fixes it) to s·(1.5·√N − 1) for N vehicles at least s = init_min_spacing_m apart. That
/// keeps the disks of diameter s below 35 % of the box grown by s (random placement jams near
/// 55 %), and leaves the 7-vehicle paper box (3 m at 1 m) as it is.
double start_box_m(const ScenarioParams& scenario);

std::expected<std::vector<core::Vec3>, std::string> start_positions(const Preset& preset, unsigned seed);

}  // namespace flock::config
