// The cell arithmetic of spatial DDS partitions (core/spatial_cells.hpp), against values computed
// by hand: floor division at negative coordinates and on borders, the 3 × 3 block, the hysteresis
// rule (a vehicle changes cell only more than hysteresis_m past a border), parameter checks, and
// the guarantee (two vehicles nearer than s − 2h are in each other's block) on a seeded walk.
#include "flock/core/spatial_cells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace flock::core {
namespace {

Cell c(std::int64_t ix, std::int64_t iy) { return Cell{ix, iy}; }

TEST(SpatialCells, CellOfIsFloorDivision) {
  EXPECT_EQ(cell_of(0.0, 0.0, 10.0), c(0, 0));
  EXPECT_EQ(cell_of(9.999, 0.001, 10.0), c(0, 0));
  EXPECT_EQ(cell_of(10.0, 20.0, 10.0), c(1, 2));     // a border belongs to the cell above it
  EXPECT_EQ(cell_of(-0.1, -10.0, 10.0), c(-1, -1));  // -0.1 / 10 floors to -1; -10 is on a border
  EXPECT_EQ(cell_of(-10.001, 25.5, 10.0), c(-2, 2));
  EXPECT_EQ(cell_of(3.0, -3.0, 1.5), c(2, -2));      // 3 / 1.5 = 2 exactly; -3 / 1.5 = -2
  EXPECT_EQ(cell_of(-0.75, 0.75, 1.5), c(-1, 0));
}

TEST(SpatialCells, CellOfRefusesWhatHasNoCell) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(cell_of(nan, 0.0, 10.0));
  EXPECT_FALSE(cell_of(0.0, inf, 10.0));
  EXPECT_FALSE(cell_of(1e300, 0.0, 10.0));  // beyond 2^52 cells
  EXPECT_FALSE(cell_of(1.0, 1.0, 0.0));     // cells off
}

TEST(SpatialCells, BlockAroundIsTheNineNeighbours) {
  const auto b = block_around(c(-1, 4));
  const std::array<Cell, 9> expected{c(-2, 3), c(-1, 3), c(0, 3), c(-2, 4), c(-1, 4),
                                     c(0, 4),  c(-2, 5), c(-1, 5), c(0, 5)};
  EXPECT_EQ(b, expected);
  EXPECT_TRUE(in_block(c(-1, 4), c(0, 5)));
  EXPECT_TRUE(in_block(c(-1, 4), c(-1, 4)));
  EXPECT_FALSE(in_block(c(-1, 4), c(1, 4)));
  EXPECT_FALSE(in_block(c(-1, 4), c(-1, 2)));
}

TEST(SpatialCells, HysteresisKeepsTheCellUntilPastTheBorder) {
  const CellParams p{2.0, 0.25};
  // No cell yet: the plain one.
  EXPECT_EQ(next_cell(std::nullopt, 1.99, 0.5, p), c(0, 0));
  EXPECT_EQ(next_cell(std::nullopt, 2.0, 0.5, p), c(1, 0));
  // In cell (0, 0) = [0, 2) × [0, 2): kept up to 0.25 m past its borders, inclusive.
  EXPECT_EQ(next_cell(c(0, 0), 2.2, 0.5, p), c(0, 0));
  EXPECT_EQ(next_cell(c(0, 0), 2.25, 0.5, p), c(0, 0));
  EXPECT_EQ(next_cell(c(0, 0), 2.26, 0.5, p), c(1, 0));
  EXPECT_EQ(next_cell(c(0, 0), -0.25, -0.25, p), c(0, 0));
  EXPECT_EQ(next_cell(c(0, 0), -0.26, 1.0, p), c(-1, 0));
  EXPECT_EQ(next_cell(c(0, 0), 1.0, -0.3, p), c(0, -1));
  EXPECT_EQ(next_cell(c(0, 0), 2.3, 2.3, p), c(1, 1));  // past a corner: the diagonal cell
  // Back from (1, 0): it stays there until 0.25 m inside (0, 0).
  EXPECT_EQ(next_cell(c(1, 0), 1.8, 0.5, p), c(1, 0));
  EXPECT_EQ(next_cell(c(1, 0), 1.7, 0.5, p), c(0, 0));
  // A jump of several cells lands in the plain cell.
  EXPECT_EQ(next_cell(c(0, 0), -5.0, 7.0, p), c(-3, 3));
  // A non-finite position changes nothing.
  EXPECT_FALSE(next_cell(c(0, 0), std::nan(""), 0.0, p));
}

TEST(SpatialCells, HoveringOnABorderDoesNotFlap) {
  const CellParams p{2.0, 0.25};
  std::optional<Cell> cell = next_cell(std::nullopt, 2.01, 1.0, p);
  int changes = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = 2.0 + 0.2 * std::sin(0.37 * i);  // ±0.2 m around the border x = 2
    const auto next = next_cell(cell, x, 1.0, p);
    if (next != cell) ++changes;
    cell = next;
  }
  EXPECT_EQ(changes, 0);
}

TEST(SpatialCells, ParamsAreChecked) {
  EXPECT_TRUE((CellParams{10.0, 0.25}.validate()));
  EXPECT_TRUE((CellParams{0.0, 0.0}.validate()));  // off
  EXPECT_TRUE((CellParams{2.0, 0.5}.validate()));  // h = s / 4: the limit
  EXPECT_FALSE((CellParams{-1.0, 0.25}.validate()));
  EXPECT_FALSE((CellParams{std::nan(""), 0.25}.validate()));
  EXPECT_FALSE((CellParams{2.0, 0.51}.validate()));
  EXPECT_FALSE((CellParams{2.0, -0.1}.validate()));
  EXPECT_TRUE((CellParams{0.0, 0.25}.validate()));  // off: the default hysteresis is no error
  const auto bad = CellParams{2.0, 0.6}.validate();
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().field, "cell_hysteresis_m");
  EXPECT_NE(bad.error().message.find("0.6"), std::string::npos) << bad.error().message;
  EXPECT_DOUBLE_EQ((CellParams{10.0, 0.25}.guaranteed_radius_m()), 9.5);
  EXPECT_DOUBLE_EQ((CellParams{2.0, 0.25}.guaranteed_radius_m()), 1.5);
}

// The guarantee on seeded random walks of two vehicles, each tracking its cell with hysteresis:
// whenever they are nearer than s − 2h, each is in the other's 3 × 3 block.
TEST(SpatialCells, NearVehiclesAreInEachOthersBlock) {
  const CellParams p{2.0, 0.25};
  std::mt19937 rng(7);
  std::normal_distribution<double> step(0.0, 0.05);
  double ax = 0.3, ay = 0.3, bx = 1.0, by = -0.5;
  std::optional<Cell> a, b;
  int near = 0;
  for (int i = 0; i < 200000; ++i) {
    ax += step(rng);
    ay += step(rng);
    bx += step(rng) + 0.3 * (ax - bx) * 0.01;  // B loosely follows A, so they meet often
    by += step(rng) + 0.3 * (ay - by) * 0.01;
    a = next_cell(a, ax, ay, p);
    b = next_cell(b, bx, by, p);
    if (std::hypot(ax - bx, ay - by) < p.guaranteed_radius_m()) {
      ++near;
      ASSERT_TRUE(in_block(*a, *b)) << "step " << i;
    }
  }
  EXPECT_GT(near, 1000);
}

}  // namespace
}  // namespace flock::core
