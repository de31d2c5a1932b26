#include "flock/core/mrf_params.hpp"

#include <cmath>
#include "flock/core/detail/param_check.hpp"

namespace flock::core {
using detail::refuse;
double MrfParams::desired_distance_m() const {
  return std::log((repulsion_gain / repulsion_range_m) / (attraction_gain / attraction_range_m)) /
         (1.0 / repulsion_range_m - 1.0 / attraction_range_m);
}

std::expected<void, ParamError> MrfParams::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (dimension != 2 && dimension != 3) return refuse("dimension", dimension, "must be 2 or 3");
  if (k_neighbours < 0 || k_neighbours > 64) return refuse("k_neighbours", k_neighbours, "must be in 0..64");
  if (leader_within_k && k_neighbours < 1)
    return refuse("k_neighbours", k_neighbours, "must be >= 1 when the leader is one of the k neighbours");
  if (!(sensing_radius_m > 0.0)) return refuse("sensing_radius_m", sensing_radius_m, "must be > 0 (inf = unlimited)");
  if (!positive(attraction_gain)) return refuse("attraction_gain", attraction_gain, "must be > 0");
  if (!positive(repulsion_gain)) return refuse("repulsion_gain", repulsion_gain, "must be > 0");
  if (!positive(attraction_range_m)) return refuse("attraction_range_m", attraction_range_m, "must be > 0");
  if (!positive(repulsion_range_m)) return refuse("repulsion_range_m", repulsion_range_m, "must be > 0");
  if (!(attraction_gain * repulsion_range_m < repulsion_gain * attraction_range_m))
    return refuse("repulsion_range_m", repulsion_range_m,
                  "a*k_r < b*k_a is required for Psi_a to have a minimum");
  if (!(repulsion_range_m < attraction_range_m))
    return refuse("repulsion_range_m", repulsion_range_m, "must be below attraction_range_m");
  if (direction_count < 1 || direction_count > 64) return refuse("direction_count", direction_count, "must be in 1..64");
  if (dimension == 3 && (elevation_count < 1 || elevation_count > 16))
    return refuse("elevation_count", elevation_count, "must be in 1..16 for dimension 3");
  if (!positive(input_step_mps2)) return refuse("input_step_mps2", input_step_mps2, "must be > 0");
  if (!positive(max_input_mps2) || max_input_mps2 < input_step_mps2 * (1 - 1e-9))
    return refuse("max_input_mps2", max_input_mps2, "must be >= input_step_mps2");
  if (max_input_mps2 / input_step_mps2 > 32)
    return refuse("input_step_mps2", input_step_mps2, "gives more than 32 magnitudes");
  if (!positive(max_speed_mps)) return refuse("max_speed_mps", max_speed_mps, "must be > 0");
  if (!positive(horizon_s) || horizon_s > 10) return refuse("horizon_s", horizon_s, "must be in (0, 10]");
  if (!positive(period_s) || period_s > 1) return refuse("period_s", period_s, "must be in (0, 1]");
  if (!(std::isfinite(command_lead_s) && command_lead_s >= 0.0 && command_lead_s <= 10.0))
    return refuse("command_lead_s", command_lead_s, "must be in [0, 10] (0 = the control period)");
  if (!positive(alignment_scale)) return refuse("alignment_scale", alignment_scale, "must be > 0");
  if (!positive(input_scale)) return refuse("input_scale", input_scale, "must be > 0");
  if (!positive(input_turn_scale_rad)) return refuse("input_turn_scale_rad", input_turn_scale_rad, "must be > 0");
  if (!positive(velocity_scale_mps)) return refuse("velocity_scale_mps", velocity_scale_mps, "must be > 0");
  if (!(smoothing > 0.0 && smoothing <= 1.0)) return refuse("smoothing", smoothing, "alpha must be in (0, 1]");
  if (!(std::isfinite(collision_radius_m) && collision_radius_m >= 0.0))
    return refuse("collision_radius_m", collision_radius_m, "must be >= 0");
  if (!positive(collision_penalty)) return refuse("collision_penalty", collision_penalty, "must be > 0");
  if (!positive(convergence_epsilon) || convergence_epsilon >= 1)
    return refuse("convergence_epsilon", convergence_epsilon, "must be in (0, 1)");
  if (max_iterations < 1 || max_iterations > 1000) return refuse("max_iterations", max_iterations, "must be in 1..1000");
  return {};
}

MrfParams paper_experiment_params() {
  MrfParams p;
  p.k_neighbours = 2;
  p.repulsion_range_m = 0.27;
  p.period_s = 0.02;
  p.horizon_s = 0.1;
  p.input_turn_scale_rad = 2.0;
  p.velocity_scale_mps = 1.0;
  p.smoothing = 0.9;
  p.collision_radius_m = 0.1;
  return p;
}

}  // namespace flock::core
