// UniformGrid against brute force: every query returns exactly the set a scan of every point
// finds (same norm, same comparison), on seeded random clouds, on points sitting on cell borders
// and at negative coordinates; and the flight metrics built on it equal their all-pairs definition.
#include "flock/core/metrics.hpp"
#include "flock/core/spatial_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace flock::core {
namespace {

std::set<std::uint32_t> indices(const std::vector<GridHit>& hits) {
  std::set<std::uint32_t> out;
  for (const auto& h : hits) out.insert(h.index);
  EXPECT_EQ(out.size(), hits.size()) << "a point came twice";
  return out;
}

std::set<std::uint32_t> brute_within(const std::vector<Vec3>& pts, const Vec3& c, double r) {
  std::set<std::uint32_t> out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if ((pts[i] - c).norm() <= r) out.insert(static_cast<std::uint32_t>(i));
  return out;
}

/// Every point at most as far as the k-th nearest (ties included) and within r.
std::set<std::uint32_t> brute_nearest(const std::vector<Vec3>& pts, const Vec3& c, std::size_t k, double r) {
  std::vector<double> d;
  for (const auto& p : pts) {
    const double di = (p - c).norm();
    if (di <= r) d.push_back(di);  // NaN never is
  }
  std::sort(d.begin(), d.end());
  const double bound = d.size() >= k ? d[k - 1] : r;
  return brute_within(pts, c, std::min(bound, r));
}

std::vector<Vec3> cloud(std::mt19937& rng, int n, double half_width_m, bool planar) {
  std::uniform_real_distribution<double> u(-half_width_m, half_width_m);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng) - 3.0, u(rng) + 1.0, planar ? 1.0 : u(rng));
  return pts;
}

TEST(UniformGrid, WithinAndNearestMatchBruteForceOnRandomClouds) {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int queries = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + static_cast<int>(unit(rng) * 300);
    const double half = 0.5 + unit(rng) * 20.0;
    const bool planar = trial % 2 == 0;
    const auto pts = cloud(rng, n, half, planar);
    // Requested cells from far too small to far too big, and the automatic size.
    const double cell = trial % 5 == 0 ? 0.0 : std::pow(10.0, -2.0 + 4.0 * unit(rng));
    const UniformGrid grid(pts, cell);
    ASSERT_EQ(grid.size(), pts.size());
    std::vector<GridHit> hits;
    for (int q = 0; q < 30; ++q) {
      // Centres on points (the runner's queries), near the cloud and well outside it.
      const Vec3 c = q % 3 == 0 ? pts[static_cast<std::size_t>(q) % pts.size()]
                                : Vec3(-3.0 + (unit(rng) - 0.5) * 3.0 * half, 1.0 + (unit(rng) - 0.5) * 3.0 * half,
                                       planar ? 1.0 : (unit(rng) - 0.5) * 3.0 * half);
      const double r = q % 7 == 0 ? std::numeric_limits<double>::infinity() : unit(rng) * half;
      grid.within(c, r, hits);
      ASSERT_EQ(indices(hits), brute_within(pts, c, r)) << "trial " << trial << " query " << q;
      for (const auto& h : hits) EXPECT_EQ(h.distance_m, (pts[h.index] - c).norm());
      const std::size_t k = 1 + static_cast<std::size_t>(unit(rng) * 6);
      grid.nearest(c, k, hits, r);
      ASSERT_EQ(indices(hits), brute_nearest(pts, c, k, r)) << "trial " << trial << " query " << q << " k " << k;
      ++queries;
    }
  }
  EXPECT_EQ(queries, 40 * 30);
}

TEST(UniformGrid, PointsOnCellBordersAndNegativeCoordinates) {
  // A lattice at multiples of the cell size around the origin: every point sits on a cell border,
  // and its lattice neighbours are exactly one radius away (d <= r includes them).
  std::vector<Vec3> pts;
  for (int x = -4; x <= 4; ++x)
    for (int y = -4; y <= 4; ++y) pts.emplace_back(0.5 * x, 0.5 * y, -1.0);
  for (double cell : {0.5, 0.25, 1.0, 0.0}) {
    const UniformGrid grid(pts, cell);
    std::vector<GridHit> hits;
    for (const auto& c : pts) {
      grid.within(c, 0.5, hits);
      EXPECT_EQ(indices(hits), brute_within(pts, c, 0.5));
      for (std::size_t k : {1u, 2u, 5u, 9u}) {
        grid.nearest(c, k, hits);
        EXPECT_EQ(indices(hits), brute_nearest(pts, c, k, std::numeric_limits<double>::infinity()))
            << "cell " << cell << " k " << k;
      }
    }
    // A centre on the lattice's corner border between cells, with ties at every distance.
    grid.nearest(Vec3(-0.25, -0.25, -1.0), 3, hits);
    EXPECT_EQ(indices(hits).size(), 4u);  // four at the same distance: all of them
  }
}

TEST(UniformGrid, NonFiniteAndDegenerateInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Vec3> pts{Vec3(0, 0, 0), Vec3(nan, 0, 0), Vec3(1, 0, 0), Vec3(inf, 0, 0), Vec3(0, 0, 0)};
  const UniformGrid grid(pts);
  EXPECT_EQ(grid.size(), 5u);
  std::vector<GridHit> hits;
  // The all-points definition, whatever the coordinates: the inf point is within an infinite
  // radius (distance inf), the NaN one never.
  const Vec3 centres[] = {Vec3::Zero(), Vec3(nan, 0, 0), Vec3(-inf, 0, 0), Vec3(1e20, 0, 0), Vec3(0, -3e16, 0),
                          Vec3(0.5, 0, 0)};
  for (const Vec3& c : centres)
    for (double r : {0.0, 0.7, 2.0, 1e30, inf, nan}) {
      grid.within(c, r, hits);
      EXPECT_EQ(indices(hits), brute_within(pts, c, r)) << c.transpose() << " r " << r;
      for (std::size_t k : {1u, 2u, 4u, 5u, 6u}) {
        grid.nearest(c, k, hits, r);
        EXPECT_EQ(indices(hits), brute_nearest(pts, c, k, r)) << c.transpose() << " r " << r << " k " << k;
      }
    }
  grid.within(Vec3::Zero(), inf, hits);
  EXPECT_EQ(indices(hits), (std::set<std::uint32_t>{0, 2, 3, 4}));
  grid.nearest(Vec3::Zero(), 1, hits);
  EXPECT_EQ(indices(hits), (std::set<std::uint32_t>{0, 4}));  // both at distance 0
  grid.nearest(Vec3::Zero(), 0, hits);
  EXPECT_TRUE(hits.empty());
  const UniformGrid empty(std::vector<Vec3>{});
  empty.nearest(Vec3::Zero(), 3, hits);
  EXPECT_TRUE(hits.empty());
  // A far outlier makes cells bigger, never more of them.
  const UniformGrid sparse(std::vector<Vec3>{Vec3::Zero(), Vec3(1e6, 1e6, 0)}, 0.01);
  EXPECT_GE(sparse.cell_size_m(), 1e5);
}

TEST(InstantMetrics, NearestOtherAndUnsafeEqualTheAllPairsDefinition) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + static_cast<int>(unit(rng) * 400);
    const auto pts = cloud(rng, n, 0.3 + unit(rng) * 15.0, trial % 3 != 0);
    std::vector<VehicleState> vs(pts.size());
    std::vector<std::vector<int>> nb(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      vs[i].id = static_cast<int>(i) + 1;
      vs[i].position_m = pts[i];
    }
    if (trial == 5) vs[1].position_m = vs[0].position_m;  // two at one spot
    if (trial == 7) vs[1].position_m.x() = std::numeric_limits<double>::quiet_NaN();
    if (trial == 8) vs[0].position_m.y() = std::numeric_limits<double>::infinity();
    const double r_coll = 0.02 + unit(rng) * 0.2;
    // Expected: every pair.
    double d_min = std::numeric_limits<double>::infinity(), d_max = 0.0, d_sum = 0.0;
    bool unsafe = false;
    for (std::size_t i = 0; i < vs.size(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < vs.size(); ++j) {
        if (i == j) continue;
        const double d = (vs[i].position_m - vs[j].position_m).norm();
        nearest = std::min(nearest, d);
        unsafe = unsafe || d < 2.0 * r_coll;
      }
      d_min = std::min(d_min, nearest);
      d_max = std::max(d_max, nearest);
      d_sum += nearest;
    }
    const auto m = compute_instant_metrics(vs, nb, r_coll);
    EXPECT_EQ(m.d_min_m, d_min) << "trial " << trial;
    EXPECT_EQ(m.d_max_m, d_max) << "trial " << trial;
    EXPECT_EQ(m.d_avg_m, d_sum / static_cast<double>(vs.size())) << "trial " << trial;
    EXPECT_EQ(m.unsafe, unsafe) << "trial " << trial;
  }
}

}  // namespace
}  // namespace flock::core
