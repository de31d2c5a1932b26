#pragma once
// Vectorisable elementwise helpers for the MRF hot path (Eigen arrays only).

#include <Eigen/Core>

#include <numbers>

namespace flock::core::detail {

/// acos(x) for x in [-1, 1] by Abramowitz & Stegun 4.4.46: |error| ≤ 2e-8 rad. Branch-free, so
/// Eigen vectorises it; std::acos is scalar and dominated the pair-energy cost.
template <typename Derived>
auto fast_acos(const Eigen::ArrayBase<Derived>& x) {
  using Array = Eigen::Array<typename Derived::Scalar, Derived::RowsAtCompileTime,
                             Derived::ColsAtCompileTime>;
  const Array ax = x.abs().min(1.0);
  const Array poly =
      ((((((-0.0012624911 * ax + 0.0066700901) * ax - 0.0170881256) * ax + 0.0308918810) * ax -
          0.0501743046) * ax + 0.0889789874) * ax - 0.2145988016) * ax + 1.5707963050;
  const Array r = (1.0 - ax).sqrt() * poly;
  return Array((x < 0.0).select(std::numbers::pi - r, r));
}

}  // namespace flock::core::detail
