#pragma once
// The paper's potential functions (algorithm.md §4). Energies: lower is better.
// Each formula is written once, as a template over a scalar (double or float) or an Eigen array
// expression, in the precision of its arguments: the scalar API below (used by the tests and the
// metrics) and the MRF step's vectorised energies (double unary terms, float pair tables) call the
// same templates. Angles are the callers' job: angle_between_rad here, and on the hot path
// detail::fast_acos (A&S 4.4.46, within 2e-8 rad of std::acos) of the same clamped cosines.
// exp is std::exp on scalars, Eigen's on double arrays, and detail::fast_exp on float arrays
// (Cephes' expf, within 3 ulp); Ψ_align also takes the exp as an argument, which the pair tables
// use for detail::SmallExp when its exponent is known to be small (fast_math.hpp).
// Angle convention: the angle between two vectors is 0 when either has norm below 1e-9.

#include "flock/core/detail/fast_math.hpp"
#include "flock/core/mrf_params.hpp"
#include "flock/core/types.hpp"

#include <cmath>
#include <type_traits>

namespace flock::core {

inline constexpr double kTinyNorm = 1e-9;

namespace detail {
/// x/k in precision S: double divides; float multiplies by the rounded reciprocal 1/k (a multiply
/// is several times cheaper than a divide in the pair tables' vector loops; the two differ by
/// float rounding only). Either way the results the controller has always flown with.
template <typename S>
struct Divisor {
  explicit Divisor(double k) : value(static_cast<S>(k)) {}
  S value;
  template <typename T>
  auto divide(const T& x) const { return x / value; }
};
template <>
struct Divisor<float> {
  explicit Divisor(double k) : inverse(static_cast<float>(1.0 / k)) {}
  float inverse;
  template <typename T>
  auto divide(const T& x) const { return x * inverse; }
};

/// exp of a scalar (std::exp) or, elementwise, of an Eigen array expression (a lazy expression):
/// Eigen's exp in double, detail::fast_exp (within 2 ulp of std::exp) in float.
template <typename T>
auto exp_of(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) return std::exp(x);
  else if constexpr (std::is_same_v<typename T::Scalar, float>) return detail::fast_exp(x);
  else return x.exp();
}
/// exp_of as a function object: the exp that the templates below use unless told otherwise.
struct AnyExp {
  template <typename T>
  auto operator()(const T& x) const { return exp_of(x); }
};
}  // namespace detail

/// The pair terms' coefficients in precision S (double: scalar API and unary energies; float: the
/// MRF step's candidate × candidate tables, whose |Ψ| = O(10) sits far above float resolution).
template <typename S>
struct PairPotential {
  S attraction_gain;             ///< a
  S repulsion_gain;              ///< b
  detail::Divisor<S> attraction_range_m;  ///< k_a
  detail::Divisor<S> repulsion_range_m;   ///< k_r
  S min_gap_m;                   ///< 2·r_coll: closer predicted pairs get the collision penalty
  S collision_penalty;
  S alignment_s_per_m;           ///< t_p/k_l: Ψ_align's exponent per (m/s of |v_i'|) per rad

  explicit PairPotential(const MrfParams& p)
      : attraction_gain(static_cast<S>(p.attraction_gain)),
        repulsion_gain(static_cast<S>(p.repulsion_gain)),
        attraction_range_m(p.attraction_range_m),
        repulsion_range_m(p.repulsion_range_m),
        min_gap_m(static_cast<S>(2.0 * p.collision_radius_m)),
        collision_penalty(static_cast<S>(p.collision_penalty)),
        alignment_s_per_m(static_cast<S>(p.horizon_s / p.alignment_scale)) {}
};

/// Ψ_a(d) = −a·exp(−d/k_a) + b·exp(−d/k_r)   (eq. attraction and repulsion), d a scalar or array.
template <typename S, typename T>
auto attraction_repulsion(const PairPotential<S>& k, const T& distance_m) {
  return -k.attraction_gain * detail::exp_of(k.attraction_range_m.divide(-distance_m)) +
         k.repulsion_gain * detail::exp_of(k.repulsion_range_m.divide(-distance_m));
}

/// Ψ_a(d), or the collision penalty where d < 2·r_coll (the hard constraint), for one distance.
template <typename S>
S separation_energy(const PairPotential<S>& k, S distance_m) {
  return distance_m < k.min_gap_m ? k.collision_penalty : attraction_repulsion(k, distance_m);
}

/// The same elementwise into `out` (a plain array distinct from `distance_m`), by a vectorised
/// select (detail::select_below).
template <typename S, typename ArrayT>
inline void separation_energy(const PairPotential<S>& k, const ArrayT& distance_m, ArrayT& out) {
  out = detail::select_below(distance_m, k.min_gap_m,
                             ArrayT::Constant(distance_m.rows(), distance_m.cols(), k.collision_penalty),
                             attraction_repulsion(k, distance_m));
}

/// |v_i'|·t_p/k_l: the factor of Δθ in Ψ_align's exponent, from the speed |v_i'|.
template <typename S, typename T>
auto alignment_rate_per_rad(const PairPotential<S>& k, const T& speed_mps) {
  return speed_mps * k.alignment_s_per_m;
}

/// Ψ_align = exp(|v_i'|·t_p·Δθ/k_l)   (eq. velocity alignment), from Δθ and the factor above;
/// `exp` may be one for a known range of the exponent (detail::SmallExp, the MRF step's tables).
template <typename T, typename U, typename Exp = detail::AnyExp>
auto alignment_from_angle(const T& angle_rad, const U& rate_per_rad, Exp exp = {}) {
  return exp(angle_rad * rate_per_rad);
}

/// exp(|u|/k_c): Ψ_acc's magnitude term, from |u|.
template <typename T>
auto input_magnitude_cost(const MrfParams& p, const T& input_norm_mps2) {
  return detail::exp_of(input_norm_mps2 / p.input_scale);
}

/// exp(Δθ(u, u_last)/k_d): Ψ_acc's turn term, from the angle.
template <typename T>
auto input_turn_cost(const MrfParams& p, const T& turn_rad) {
  return detail::exp_of(turn_rad / p.input_turn_scale_rad);
}

/// Ψ_vel = exp(|v' − v_l|/k_v)   (eq. velocity cost), from |v' − v_l|.
template <typename T>
auto velocity_error_cost(const MrfParams& p, const T& speed_error_mps) {
  return detail::exp_of(speed_error_mps / p.velocity_scale_mps);
}

// The scalar API on vectors, through the templates above.

/// Angle in [0, π] between a and b; 0 when either is (nearly) zero. Cosine clamped to [-1, 1].
double angle_between_rad(const Vec3& a, const Vec3& b);

/// Ψ_a(d) = −a·exp(−d/k_a) + b·exp(−d/k_r)   (eq. attraction and repulsion)
double attraction_repulsion(const MrfParams& p, double distance_m);

/// Ψ_a(d), or the collision penalty when d < 2·r_coll: the pair energy's distance term
double separation_energy(const MrfParams& p, double distance_m);

/// Ψ_align = exp(|v_i'|·t_p·Δθ / k_l)   (eq. velocity alignment)
double alignment(const MrfParams& p, const Vec3& velocity_i_mps, const Vec3& velocity_j_mps);

/// Ψ_acc = exp(|u|/k_c) + exp(Δθ(u, u_last)/k_d)   (eq. acceleration cost)
double input_cost(const MrfParams& p, const Vec3& input_mps2, const Vec3& last_input_mps2);

/// Ψ_vel = exp(|v' − v_l|/k_v)   (eq. velocity cost)
double velocity_cost(const MrfParams& p, const Vec3& velocity_mps, const Vec3& leader_velocity_mps);

}  // namespace flock::core
