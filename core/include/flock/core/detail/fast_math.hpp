#pragma once
// Vectorisable elementwise helpers for the MRF hot path (Eigen arrays only).

#include <Eigen/Core>

#include <numbers>

namespace flock::core::detail {

/// 1 where x < edge, 0 where x ≥ edge, for |x − edge| ≥ 1e-30. Built from min/max so Eigen 3.4
/// vectorises it; its select() is a scalar loop and made the exp calls around it scalar too.
template <typename Derived>
auto step_below(const Eigen::ArrayBase<Derived>& x, typename Derived::Scalar edge) {
  using S = typename Derived::Scalar;
  return ((edge - x) * S(1e30)).max(S(0)).min(S(1));
}

/// out = acos(x) for x in [-1, 1], by Abramowitz & Stegun 4.4.46 (|error| ≤ 2e-8 rad in exact
/// arithmetic; float storage adds its own rounding). Branch-free, so Eigen vectorises it, and it
/// writes into `out` without temporaries; std::acos is scalar and dominated the pair-energy cost.
/// `x` and `out` must be distinct plain arrays of the same shape.
template <typename ArrayT>
void fast_acos(const ArrayT& x, ArrayT& out) {
  using S = typename ArrayT::Scalar;
  out = x.abs().min(S(1));
  out = (S(1) - out).sqrt() *
        (((((((S(-0.0012624911) * out + S(0.0066700901)) * out - S(0.0170881256)) * out + S(0.0308918810)) * out -
             S(0.0501743046)) * out + S(0.0889789874)) * out - S(0.2145988016)) * out + S(1.5707963050));
  out += step_below(x, S(0)) * (S(std::numbers::pi) - S(2) * out);
}

}  // namespace flock::core::detail
