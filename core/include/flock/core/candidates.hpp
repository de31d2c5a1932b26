#pragma once
// The discrete label set μ (algorithm.md §3) and the Euler prediction over the horizon t_p.

#include "flock/core/mrf_params.hpp"
#include "flock/core/types.hpp"

#include <vector>

namespace flock::core {

/// 2-D: {0} ∪ {u_t·[sin jθ, cos jθ, 0]}, u_t ∈ {Δu, 2Δu, …, ≤ u_max}, j = 1..n_a  → 1 + n_u·n_a.
/// 3-D: the same magnitudes on azimuth steps 2π/n_a over `elevation_count` rings strictly between
/// the poles, plus both poles → 1 + n_u·(n_a·n_e + 2). Index 0 is always the zero input.
std::vector<Vec3> make_candidates(const MrfParams& p);

/// Number of magnitudes Δu, 2Δu, … not exceeding u_max (with a 1e-9 tolerance).
int magnitude_count(const MrfParams& p);

struct Prediction {
  Vec3 position_m;
  Vec3 velocity_mps;
};

/// p' = p + v·t_p + u·t_p²/2,  v' = v + u·t_p   (eq. Eular prediction)
inline Prediction predict(const Vec3& p, const Vec3& v, const Vec3& u, double horizon_s) {
  return {p + v * horizon_s + 0.5 * horizon_s * horizon_s * u, v + horizon_s * u};
}

}  // namespace flock::core
