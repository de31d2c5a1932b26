#pragma once
// The paper's potential functions (algorithm.md §4). Energies: lower is better.
// Angle convention: the angle between two vectors is 0 when either has norm below 1e-9.

#include "flock/core/mrf_params.hpp"
#include "flock/core/types.hpp"

namespace flock::core {

inline constexpr double kTinyNorm = 1e-9;

/// Angle in [0, π] between a and b; 0 when either is (nearly) zero. Cosine clamped to [-1, 1].
double angle_between_rad(const Vec3& a, const Vec3& b);

/// Ψ_a(d) = −a·exp(−d/k_a) + b·exp(−d/k_r)   (eq. attraction and repulsion)
double attraction_repulsion(const MrfParams& p, double distance_m);

/// Ψ_align = exp(|v_i'|·t_p·Δθ / k_l)   (eq. velocity alignment)
double alignment(const MrfParams& p, const Vec3& velocity_i_mps, const Vec3& velocity_j_mps);

/// Ψ_acc = exp(|u|/k_c) + exp(Δθ(u, u_last)/k_d)   (eq. acceleration cost)
double input_cost(const MrfParams& p, const Vec3& input_mps2, const Vec3& last_input_mps2);

/// Ψ_vel = exp(|v' − v_l|/k_v)   (eq. velocity cost)
double velocity_cost(const MrfParams& p, const Vec3& velocity_mps, const Vec3& leader_velocity_mps);

}  // namespace flock::core
