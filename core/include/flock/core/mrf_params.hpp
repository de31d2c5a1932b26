#pragma once
// Parameters of the MRF predictive controller (algorithm.md §3–§7, paper Table tab:parameters).
// Defaults are the paper's simulation column. validate() refuses out-of-range values and names
// the field; MrfController only accepts validated parameters.

#include "flock/core/types.hpp"

#include <expected>
#include <limits>

namespace flock::core {

struct MrfParams {
  int dimension = 2;                 ///< 2 (fixed altitude) or 3
  int k_neighbours = 3;              ///< k nearest followers (leader comes on top)
  /// Neighbour rule. false (default, algorithm.md §2): k nearest followers plus the leader.
  /// true: the paper's sentence read literally, "the maximum number of neighbouring UAVs is k"
  /// and "the leader must become a neighbour": the leader plus the k − 1 nearest followers.
  bool leader_within_k = false;
  double sensing_radius_m = std::numeric_limits<double>::infinity();
  // Attraction–repulsion Ψ_a(d) = -a·exp(-d/k_a) + b·exp(-d/k_r)
  double attraction_gain = 8.0;      ///< a
  double repulsion_gain = 10.0;      ///< b
  double attraction_range_m = 1.5;   ///< k_a
  double repulsion_range_m = 0.2;    ///< k_r
  // Candidate set μ
  int direction_count = 6;           ///< n_a
  int elevation_count = 3;           ///< 3-D only: rings strictly between the poles
  double input_step_mps2 = 0.14;     ///< Δu
  double max_input_mps2 = 0.7;       ///< u_max
  double max_speed_mps = 0.35;       ///< v_max
  // Prediction and timing
  double horizon_s = 0.15;           ///< t_p
  double period_s = 0.05;            ///< Δt
  /// Lead of the velocity command v* = v + u*·lead. 0 (default) uses the step's dt, as the
  /// paper's eq. (velocity command). A vehicle with a first-order velocity lag τ realises u*
  /// only with lead = τ (see the experiment preset).
  double command_lead_s = 0.0;
  // Potentials
  double alignment_scale = 4.0;      ///< k_l
  double input_scale = 7.0;          ///< k_c
  double input_turn_scale_rad = 15.0;///< k_d
  double velocity_scale_mps = 2.0;   ///< k_v
  // Smoothing and safety
  double smoothing = 0.8;            ///< α in u* = (1-α)u_last + αu
  double collision_radius_m = 0.12;  ///< r_coll; pairs predicted closer than 2·r_coll are refused
  double collision_penalty = 1.0e4;  ///< energy of a refused pair (finite so Q·Ψ never forms 0·∞)
  // Mean-field inference
  double convergence_epsilon = 1e-3; ///< stop when max |ΔQ| < ε
  int max_iterations = 20;

  /// Minimum of Ψ_a: d_t = ln((b/k_r)/(a/k_a)) / (1/k_r − 1/k_a).
  double desired_distance_m() const;
  std::expected<void, ParamError> validate() const;
};

/// The experiment column of the paper's table (k=2, k_r=0.27, Δt=0.02, t_p=0.1, k_d=2, k_v=1,
/// α=0.9, r_coll=0.1). v_max is not given by the paper; 0.35 m/s is kept.
MrfParams paper_experiment_params();

}  // namespace flock::core
