#include "flock/experiment/experiment.hpp"

#include "flock/core/controller_factory.hpp"
#include "flock/core/leader_path.hpp"
#include "flock/core/neighbours.hpp"
#include "flock/sim/vehicle_model.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

namespace flock::experiment {
namespace {
constexpr double kLeaderTrackingGain_per_s = 1.0;
}

std::expected<std::unique_ptr<core::Controller>, std::string> make_controller(const config::Preset& preset,
                                                                               const std::string& name) {
  const auto kind = core::parse_controller_kind(name);
  if (!kind) return std::unexpected(kind.error());
  auto c = core::make_controller(*kind, {preset.mrf, preset.vasarhelyi, preset.olfati});
  if (!c) return std::unexpected(c.error().message);
  return std::move(*c);
}

std::expected<std::vector<core::Vec3>, std::string> start_positions(const config::Preset& preset, unsigned seed) {
  const auto& sc = preset.scenario;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-0.5 * sc.init_box_m, 0.5 * sc.init_box_m);
  std::vector<core::Vec3> pos{core::Vec3(sc.path.start_m.x(), sc.path.start_m.y(), sc.altitude_m)};
  constexpr int kTries = 100000;
  for (int i = 1; i < sc.vehicles; ++i) {
    bool placed = false;
    for (int t = 0; t < kTries && !placed; ++t) {
      const core::Vec3 c(pos[0].x() + coord(rng), pos[0].y() + coord(rng), sc.altitude_m);
      placed = true;
      for (const auto& q : pos)
        if ((q - c).norm() < sc.init_min_spacing_m) placed = false;
      if (placed) pos.push_back(c);
    }
    if (!placed)
      return std::unexpected("cannot place " + std::to_string(sc.vehicles) + " vehicles " +
                             std::to_string(sc.init_min_spacing_m) + " m apart in a " +
                             std::to_string(sc.init_box_m) + " m box; enlarge scenario.init_box_m");
  }
  return pos;
}

std::expected<common::RunRecorder, std::string> run(const config::Preset& preset, const RunOptions& options) {
  auto controller = make_controller(preset, options.controller);
  if (!controller) return std::unexpected(controller.error());
  auto path = core::make_path(preset.scenario.path);
  if (!path) return std::unexpected(path.error());
  auto starts = start_positions(preset, options.seed);
  if (!starts) return std::unexpected(starts.error());

  const int n = preset.scenario.vehicles;
  const double dt = preset.mrf.period_s;
  const long steps = std::lround(preset.scenario.duration_s / dt);
  std::vector<std::unique_ptr<sim::VehicleModel>> models;
  std::vector<core::VehicleState> states(n);
  for (int i = 0; i < n; ++i) {
    auto m = sim::make_vehicle_model(preset.vehicle, options.seed * 1000u + static_cast<unsigned>(i));
    if (!m) return std::unexpected("vehicle." + m.error().message);
    (*m)->reset((*starts)[i], core::Vec3::Zero());
    models.push_back(std::move(*m));
    states[i].id = i + 1;
    states[i].role = i == 0 ? core::Role::kLeader : core::Role::kFollower;
    states[i].position_m = (*starts)[i];
  }

  common::RunInfo info{options.controller, preset.name, preset.scenario.name, options.seed, dt,
                       preset.mrf.desired_distance_m(), preset.mrf.collision_radius_m};
  info.dt_s = dt * options.record_every;
  common::RunRecorder recorder(info);
  std::vector<common::RecordedVehicle> frame(n);
  std::vector<core::Vec3> commands(n);
  const double altitude = preset.scenario.altitude_m;
  const double leader_lead_s = preset.mrf.command_lead_s > 0.0 ? preset.mrf.command_lead_s : dt;
  // The in-process leader was never cut to v_max (the path's speed is below it); flock-leader is.
  const double leader_max_speed_mps = std::numeric_limits<double>::infinity();

  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    for (int i = 0; i < n; ++i) {
      states[i].position_m = models[i]->position_m();
      states[i].velocity_mps = models[i]->velocity_mps();
    }
    // Leader: track the reference path with feed-forward plus a proportional correction.
    const core::PathSample ref = (*path)->at(t);
    core::Vec3 ref_pos = ref.position_m;
    ref_pos.z() = altitude;
    const core::LeaderCommand lc = core::track_leader_path({ref_pos, ref.velocity_mps}, states[0].position_m,
                                                           states[0].velocity_mps, kLeaderTrackingGain_per_s,
                                                           leader_max_speed_mps, leader_lead_s);
    const core::Vec3 leader_cmd = lc.velocity_cmd_mps;
    frame[0].state = states[0];
    frame[0].state.last_input_mps2 = lc.input_mps2;
    frame[0].mode = "LEADER";
    frame[0].neighbour_ids.clear();
    commands[0] = leader_cmd;

    for (int i = 1; i < n; ++i) {
      const auto sel = core::select_neighbours(states[i], states, preset.mrf.k_neighbours,
                                               preset.mrf.sensing_radius_m, preset.mrf.leader_within_k);
      std::optional<core::VehicleState> leader;
      if (sel.has_leader) leader = sel.leader;
      const auto t0 = std::chrono::steady_clock::now();
      const core::ControlOutput out = (*controller)->step(states[i], sel.followers, leader, dt);
      if (options.measure_step_time && k % options.record_every == 0) {
        const auto t1 = std::chrono::steady_clock::now();
        recorder.add_step_time_us(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
      commands[i] = out.velocity_cmd_mps;
      auto& fv = frame[i];
      fv.state = states[i];
      fv.state.last_input_mps2 = out.input_mps2;
      fv.mode = out.braking ? "BRAKING" : "FLOCKING";
      fv.neighbour_ids.clear();
      for (const auto& f : sel.followers) fv.neighbour_ids.push_back(f.id);
      if (sel.has_leader) fv.neighbour_ids.push_back(sel.leader.id);
    }
    if (k % options.record_every == 0) recorder.record(t, frame);
    for (int i = 0; i < n; ++i) {
      states[i].last_input_mps2 = frame[i].state.last_input_mps2;
      models[i]->set_velocity_command(commands[i], t);
      models[i]->advance(t, dt);
    }
  }
  return recorder;
}

}  // namespace flock::experiment
