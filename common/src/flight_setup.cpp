#include "flock/common/flight_setup.hpp"

#include "flock/core/controller_factory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <unordered_map>

namespace flock::config {

std::expected<std::unique_ptr<core::Controller>, std::string> make_controller(const Preset& preset,
                                                                               const std::string& name) {
  const auto kind = core::parse_controller_kind(name.empty() ? preset.controller : name);
  if (!kind) return std::unexpected(kind.error());
  auto c = core::make_controller(*kind, {preset.mrf, preset.vasarhelyi, preset.olfati});
  if (!c) return std::unexpected(c.error().message);
  return std::move(*c);
}

std::expected<std::unique_ptr<core::Guidance>, std::string> make_follower_guidance(const Preset& preset,
                                                                                   const std::string& name) {
  auto c = make_controller(preset, name);
  if (!c) return std::unexpected(c.error());
  return core::make_follower_guidance(std::move(*c), follower_guidance_params(preset));
}

core::FollowerGuidanceParams follower_guidance_params(const Preset& preset) {
  return {preset.mrf.k_neighbours, preset.mrf.sensing_radius_m, preset.mrf.leader_within_k};
}

std::expected<std::unique_ptr<core::Guidance>, std::string> make_leader_guidance(const Preset& preset) {
  core::LeaderGuidanceParams p;
  p.position_gain_per_s = kLeaderPositionGain_per_s;
  p.max_speed_mps = preset.mrf.max_speed_mps;
  p.command_lead_s = preset.mrf.command_lead_s;
  p.guard = core::SeparationGuard{2.0 * preset.mrf.collision_radius_m + 0.1, 1.0};
  return core::make_leader_guidance(preset.scenario.path, p);
}

double start_box_m(const ScenarioParams& sc) {
  if (sc.init_box_fixed) return sc.init_box_m;
  const double fits_m = sc.init_min_spacing_m * (1.5 * std::sqrt(static_cast<double>(sc.vehicles)) - 1.0);
  return std::max(sc.init_box_m, fits_m);
}

std::expected<std::vector<core::Vec3>, std::string> start_positions(const Preset& preset, unsigned seed) {
  const auto& sc = preset.scenario;
  const double box_m = start_box_m(sc);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-0.5 * box_m, 0.5 * box_m);
  std::vector<core::Vec3> pos{core::Vec3(sc.path.start_m.x(), sc.path.start_m.y(), sc.altitude_m)};
  // The placed vehicles by square cell of the minimum spacing s: a vehicle closer than s to a
  // candidate lies within one cell of it (two, to be safe from rounding at cell borders), so
  // checking those cells rejects exactly the candidates a check against every placed vehicle
  // would, in O(1) instead of O(N) (10 000 vehicles: 0.03 s instead of 0.6 s).
  const double s_m = sc.init_min_spacing_m;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> placed_in;
  auto cell = [&](double x) { return static_cast<std::int64_t>(std::floor(x / s_m)); };
  auto key = [](std::int64_t ix, std::int64_t iy) {
    return (static_cast<std::uint64_t>(ix) << 32) ^ static_cast<std::uint64_t>(iy & 0xffffffff);
  };
  auto too_close = [&](const core::Vec3& c) {
    if (!(s_m > 0.0)) return false;
    const auto cx = cell(c.x()), cy = cell(c.y());
    for (std::int64_t ix = cx - 2; ix <= cx + 2; ++ix)
      for (std::int64_t iy = cy - 2; iy <= cy + 2; ++iy) {
        const auto it = placed_in.find(key(ix, iy));
        if (it == placed_in.end()) continue;
        for (std::size_t q : it->second)
          if ((pos[q] - c).norm() < s_m) return true;
      }
    return false;
  };
  auto place = [&](const core::Vec3& c) {
    pos.push_back(c);
    if (s_m > 0.0) placed_in[key(cell(c.x()), cell(c.y()))].push_back(pos.size() - 1);
  };
  const core::Vec3 first = pos[0];
  pos.clear();
  place(first);
  constexpr int kTries = 100000;
  for (int i = 1; i < sc.vehicles; ++i) {
    bool placed = false;
    for (int t = 0; t < kTries && !placed; ++t) {
      const core::Vec3 c(pos[0].x() + coord(rng), pos[0].y() + coord(rng), sc.altitude_m);
      placed = !too_close(c);
      if (placed) place(c);
    }
    if (!placed)
      return std::unexpected("cannot place " + std::to_string(sc.vehicles) + " vehicles " +
                             std::to_string(sc.init_min_spacing_m) + " m apart in a " +
                             std::to_string(box_m) + " m box; enlarge scenario.init_box_m or set "
                             "scenario.init_box_scaling = grow");
  }
  return pos;
}

}  // namespace flock::config
