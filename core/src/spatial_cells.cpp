#include "flock/core/spatial_cells.hpp"

#include "flock/core/detail/param_check.hpp"

#include <cmath>

namespace flock::core {

using detail::refuse;

namespace {
constexpr double kMaxCellIndex = 4503599627370496.0;  // 2^52: every index is exact in a double

std::optional<std::int64_t> index_of(double v_m, double cell_size_m) {
  const double i = std::floor(v_m / cell_size_m);
  if (!std::isfinite(i) || std::abs(i) > kMaxCellIndex) return std::nullopt;
  return static_cast<std::int64_t>(i);
}

/// Whether v lies within cell index i (side s) widened by h on both sides.
bool within(double v_m, std::int64_t i, double s_m, double h_m) {
  const double lo = static_cast<double>(i) * s_m;
  return v_m >= lo - h_m && v_m <= lo + s_m + h_m;
}
}  // namespace

std::expected<void, ParamError> CellParams::validate() const {
  if (!(std::isfinite(cell_size_m) && (cell_size_m == 0.0 || (cell_size_m >= 1e-3 && cell_size_m <= 1e6))))
    return refuse("cell_size_m", cell_size_m, "must be 0 (off) or in [0.001, 1e6] m");
  if (!(std::isfinite(hysteresis_m) && hysteresis_m >= 0.0))
    return refuse("cell_hysteresis_m", hysteresis_m, "must be >= 0 m");
  if (enabled() && !(hysteresis_m <= 0.25 * cell_size_m))
    return refuse("cell_hysteresis_m", hysteresis_m, "must be in [0, cell_size_m / 4] m");
  return {};
}

std::optional<Cell> cell_of(double x_m, double y_m, double cell_size_m) {
  if (!(cell_size_m > 0.0)) return std::nullopt;
  const auto ix = index_of(x_m, cell_size_m);
  const auto iy = index_of(y_m, cell_size_m);
  if (!ix || !iy) return std::nullopt;
  return Cell{*ix, *iy};
}

std::array<Cell, 9> block_around(const Cell& c) {
  std::array<Cell, 9> out;
  std::size_t n = 0;
  for (std::int64_t dy = -1; dy <= 1; ++dy)
    for (std::int64_t dx = -1; dx <= 1; ++dx) out[n++] = Cell{c.ix + dx, c.iy + dy};
  return out;
}

bool in_block(const Cell& c, const Cell& other) {
  return std::abs(other.ix - c.ix) <= 1 && std::abs(other.iy - c.iy) <= 1;
}

std::optional<Cell> next_cell(const std::optional<Cell>& current, double x_m, double y_m, const CellParams& params) {
  const auto plain = cell_of(x_m, y_m, params.cell_size_m);
  if (!plain) return std::nullopt;
  if (current && within(x_m, current->ix, params.cell_size_m, params.hysteresis_m) &&
      within(y_m, current->iy, params.cell_size_m, params.hysteresis_m))
    return current;
  return plain;
}

}  // namespace flock::core
