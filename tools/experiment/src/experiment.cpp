#include "flock/experiment/experiment.hpp"

#include "worker_pool.hpp"

#include "flock/common/flight_setup.hpp"
#include "flock/core/spatial_grid.hpp"
#include "flock/core/velocity_estimator.hpp"
#include "flock/sim/vehicle_model.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <thread>

namespace flock::experiment {
namespace {

// Below this many vehicles a step is cheaper than waking a second thread.
constexpr int kParallelFrom = 16;

}  // namespace

std::expected<common::RunRecorder, std::string> run(const config::Preset& preset, const RunOptions& options) {
  const int n = preset.scenario.vehicles;
  const int threads = options.threads > 0 ? options.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  WorkerPool pool(n >= kParallelFrom ? threads : 1);
  // Every vehicle flies the guidance the agents and the leader fly (common/flight_setup.hpp).
  // The leader's keeps its path clock. A follower's is select_neighbours then a controller, and a
  // controller is stateless between steps (controller.hpp: what a follower carries from one step
  // to the next travels in its VehicleState), so the followers share one guidance per thread. Its
  // scratch memory (MRF: about 0.14 MB) then stays in the cache instead of 10 000 copies (1.4 GB)
  // being fetched from memory, one per step; the files are the same as with one per vehicle.
  auto leader = config::make_leader_guidance(preset);
  if (!leader) return std::unexpected(leader.error());
  std::vector<std::unique_ptr<core::Guidance>> follower_guidance;
  for (int w = 0; w < pool.threads() && n > 1; ++w) {
    auto g = config::make_follower_guidance(preset, options.controller);
    if (!g) return std::unexpected(g.error());
    follower_guidance.push_back(std::move(*g));
  }
  auto starts = config::start_positions(preset, options.seed);
  if (!starts) return std::unexpected(starts.error());
  if (!(std::isfinite(options.mocap_noise_m) && options.mocap_noise_m >= 0.0))
    return std::unexpected("mocap noise must be finite and >= 0, got " + std::to_string(options.mocap_noise_m));
  if (!(std::isfinite(options.mocap_rate_hz) && options.mocap_rate_hz > 0.0))
    return std::unexpected("mocap rate must be finite and > 0, got " + std::to_string(options.mocap_rate_hz));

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

  // Motion capture: with noise, each vehicle is seen as flock-mocap-bridge sees it, noisy position
  // fixes at the mocap rate through the same velocity estimator; without, the true state.
  const bool mocap = options.mocap_noise_m > 0.0;
  core::VelocityEstimatorParams vp;
  vp.position_noise_m = mocap ? options.mocap_noise_m : vp.position_noise_m;
  std::vector<core::VelocityEstimator> estimators(n, core::VelocityEstimator(vp));
  std::mt19937 noise_rng(options.seed * 7919u + 17u);
  std::normal_distribution<double> noise(0.0, mocap ? options.mocap_noise_m : 1.0);
  const double mocap_period_s = 1.0 / options.mocap_rate_hz;
  long next_fix = 0;

  common::RunInfo info{options.controller, preset.name, preset.scenario.name, options.seed, dt,
                       preset.mrf.desired_distance_m(), preset.mrf.collision_radius_m};
  info.dt_s = dt * options.record_every;
  common::RunRecorder recorder(info);
  if (!options.stream_dir.empty())
    if (auto streaming = recorder.stream_to(options.stream_dir); !streaming) return std::unexpected(streaming.error());
  std::vector<common::RecordedVehicle> frame(n);
  std::vector<core::Vec3> commands(n);
  (*leader)->on_resume(states[0], 0.0);
  for (int i = 1; i < n; ++i) follower_guidance.front()->on_resume(states[i], 0.0);
  std::vector<core::Vec3> follower_positions_m(static_cast<std::size_t>(n - 1));
  std::vector<double> step_us(n, 0.0);
  const auto rule = config::follower_guidance_params(preset);
  const auto k_nearest = static_cast<std::size_t>(std::max(rule.k_neighbours, 0));
  // One per thread, each on its own cache lines: a query rewrites its vectors' ends every time.
  struct alignas(64) Scratch {
    std::vector<core::GridHit> hits;
    std::vector<core::VehicleState> candidates;
  };
  std::vector<Scratch> scratch(static_cast<std::size_t>(pool.threads()));

  for (long k = 0; k < steps; ++k) {
    const double t = k * dt;
    for (int i = 0; i < n; ++i) {
      if (mocap && estimators[i].initialised()) {
        states[i].position_m = estimators[i].position_m();
        states[i].velocity_mps = estimators[i].velocity_mps();
      } else {
        states[i].position_m = models[i]->position_m();
        states[i].velocity_mps = models[i]->velocity_mps();
      }
    }
    // The followers' candidates come from a grid over the followers (spatial_grid.hpp): the
    // k + 1 nearest (self included, ties included) within the sensing radius, plus the leader.
    // select_neighbours keeps the k nearest of those, the very ones it finds among every state,
    // so a follower's step is the one it would take over all of them. The leader's guard looks at
    // every vehicle (one vehicle: O(N)).
    for (int i = 1; i < n; ++i) follower_positions_m[i - 1] = states[i].position_m;
    const core::UniformGrid grid(options.neighbour_grid ? follower_positions_m : std::vector<core::Vec3>{});
    const bool timed = options.measure_step_time && k % options.record_every == 0;
    // Each vehicle's step reads the states of this step and writes its own slots only, and each
    // Guidance (and its controller's workspace) belongs to one vehicle, so the threads share
    // nothing mutable and the result does not depend on their number.
    pool.for_each(n, [&](int i, int worker) {
      std::span<const core::VehicleState> others = states;
      if (i > 0 && options.neighbour_grid) {
        auto& [hits, candidates] = scratch[static_cast<std::size_t>(worker)];
        grid.nearest(states[i].position_m, k_nearest + 1, hits, rule.sensing_radius_m);
        candidates.clear();
        candidates.push_back(states[0]);
        for (const auto& h : hits) candidates.push_back(states[h.index + 1]);
        others = candidates;
      }
      const auto t0 = std::chrono::steady_clock::now();
      core::Guidance& g = i == 0 ? **leader : *follower_guidance[static_cast<std::size_t>(worker)];
      core::GuidanceOutput out = g.step(states[i], others, {}, t, dt);
      if (timed) step_us[i] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      commands[i] = out.valid ? out.velocity_cmd_mps : core::Vec3::Zero();
      auto& fv = frame[i];
      fv.state = states[i];
      fv.state.last_input_mps2 = out.input_mps2;
      fv.mode = i == 0 ? "LEADER" : out.braking ? "BRAKING" : "FLOCKING";
      fv.neighbour_ids = std::move(out.neighbour_ids);
    });
    if (timed)
      for (int i = 1; i < n; ++i) recorder.add_step_time_us(step_us[i]);
    if (k % options.record_every == 0) recorder.record(t, frame);
    for (int i = 0; i < n; ++i) {
      states[i].last_input_mps2 = frame[i].state.last_input_mps2;
      models[i]->set_velocity_command(commands[i], t);
    }
    // Physics to t + dt, stopping at each mocap fix on the way.
    double now = t;
    for (double fix_t = next_fix * mocap_period_s; mocap && fix_t <= t + dt; fix_t = ++next_fix * mocap_period_s) {
      if (fix_t > now) {
        for (auto& m : models) m->advance(now, fix_t - now);
        now = fix_t;
      }
      for (int i = 0; i < n; ++i) {
        core::Vec3 fix = models[i]->position_m();
        for (int a = 0; a < 3; ++a) fix(a) += noise(noise_rng);
        estimators[i].update(fix_t, fix);
      }
    }
    if (t + dt > now) {
      // Each model owns its state and its noise generator.
      pool.for_each(n, [&](int i, int) { models[i]->advance(now, t + dt - now); });
    }
  }
  return recorder;
}

}  // namespace flock::experiment
