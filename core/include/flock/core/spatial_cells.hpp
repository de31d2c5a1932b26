#pragma once
// Spatial cells of the ground plane (x, y in ENU metres), for spatial DDS partitions
// (docs/swarm.md "Spatial partitions"): square cells of side cell_size_m, cell (ix, iy) =
// (floor(x / cell_size_m), floor(y / cell_size_m)); the 3 × 3 block of cells around a cell; and
// the hysteresis rule that moves a vehicle to another cell only once it is more than
// hysteresis_m past its current cell's border, so a vehicle hovering on a border does not flap.
//
// The guarantee: a vehicle always lies within its cell widened by hysteresis_m on every side,
// so two vehicles less than guaranteed_radius_m() = cell_size_m − 2·hysteresis_m apart are in
// each other's 3 × 3 block. Pure arithmetic: no DDS.

#include "flock/core/types.hpp"

#include <array>
#include <cstdint>
#include <expected>
#include <optional>

namespace flock::core {

struct CellParams {
  double cell_size_m = 10.0;   ///< side of a cell; 0: no cells (spatial partitions off)
  double hysteresis_m = 0.25;  ///< how far past a border a vehicle must be to change cell
  bool enabled() const { return cell_size_m > 0.0; }
  /// cell_size_m 0 or in [1e-3, 1e6]; hysteresis_m >= 0, and with cells at most
  /// cell_size_m / 4 (the guaranteed radius keeps at least half a cell). The error names the field and value.
  std::expected<void, ParamError> validate() const;
  /// cell_size_m − 2·hysteresis_m: anyone nearer than this is in a vehicle's 3 × 3 block.
  double guaranteed_radius_m() const { return cell_size_m - 2.0 * hysteresis_m; }
};

struct Cell {
  std::int64_t ix = 0;
  std::int64_t iy = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// The cell holding (x, y): floor division, so x = −0.1 is in cell −1 and a border belongs to the
/// cell above it. nullopt for a non-finite coordinate or one beyond ±2^52 cells.
std::optional<Cell> cell_of(double x_m, double y_m, double cell_size_m);

/// The 3 × 3 block around `c`, row by row from (ix − 1, iy − 1) to (ix + 1, iy + 1); `c` is the 5th.
std::array<Cell, 9> block_around(const Cell& c);

/// Whether `other` is in the 3 × 3 block around `c` (Chebyshev distance at most 1).
bool in_block(const Cell& c, const Cell& other);

/// The hysteresis rule. No current cell: the plain cell of the position. Otherwise the current
/// cell while the position lies within it widened by hysteresis_m on every side, else the plain
/// cell of the position. nullopt (keep what you have) for a non-finite position.
std::optional<Cell> next_cell(const std::optional<Cell>& current, double x_m, double y_m, const CellParams& params);

}  // namespace flock::core
