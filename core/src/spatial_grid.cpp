#include "flock/core/spatial_grid.hpp"

#include <algorithm>
#include <cmath>

namespace flock::core {
namespace {

// A point lies in the cell floor((x − origin)/cell) up to rounding; the ring search counts the
// cells it has visited as covering a radius smaller by this fraction of a cell, so rounding never
// lets an unvisited point be nearer than the radius it believes covered.
constexpr double kCellSlack = 1e-6;
// Cell indices of a far-away centre are clamped here (well inside long) before the cast.
constexpr double kFarCell = 1e15;

/// About one point per cell: the bounding box's extent over the axes that have one, per point.
double cell_size_for(const Vec3& extent_m, std::size_t count) {
  double volume = 1.0;
  int dims = 0;
  for (int a = 0; a < 3; ++a)
    if (extent_m[a] > 0.0) {
      volume *= extent_m[a];
      ++dims;
    }
  if (dims == 0) return 1.0;
  const double cell = std::pow(volume / static_cast<double>(count), 1.0 / dims);
  return std::isfinite(cell) && cell > 0.0 ? cell : 1.0;
}

}  // namespace

UniformGrid::UniformGrid(std::span<const Vec3> positions_m, double cell_size_m) {
  std::vector<std::uint32_t> finite;
  finite.reserve(positions_m.size());
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    if (!positions_m[i].allFinite()) {
      aside_m_.push_back(positions_m[i]);
      aside_index_.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    finite.push_back(static_cast<std::uint32_t>(i));
    lo = lo.cwiseMin(positions_m[i]);
    hi = hi.cwiseMax(positions_m[i]);
  }
  if (finite.empty()) return;
  origin_m_ = lo;
  const Vec3 extent_m = hi - lo;
  double cell = std::isfinite(cell_size_m) && cell_size_m > 0.0 ? cell_size_m : cell_size_for(extent_m, finite.size());
  // At most about two cells per point, so memory and the build stay O(N).
  const double max_cells = 2.0 * static_cast<double>(finite.size()) + 8.0;
  for (;;) {
    double total = 1.0;
    for (int a = 0; a < 3; ++a) total *= std::floor(extent_m[a] / cell) + 1.0;
    if (total <= max_cells) break;
    cell *= 2.0;
  }
  cell_size_m_ = cell;
  for (int a = 0; a < 3; ++a) cells_[a] = static_cast<long>(std::floor(extent_m[a] / cell)) + 1;

  const auto cell_count = static_cast<std::size_t>(cells_[0] * cells_[1] * cells_[2]);
  std::vector<std::uint32_t> cell_of_point(finite.size());
  cell_start_.assign(cell_count + 1, 0);
  for (std::size_t p = 0; p < finite.size(); ++p) {
    const Vec3& x = positions_m[finite[p]];
    const auto c = static_cast<std::uint32_t>((cell_of(x.z(), 2) * cells_[1] + cell_of(x.y(), 1)) * cells_[0] +
                                              cell_of(x.x(), 0));
    cell_of_point[p] = c;
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  points_m_.resize(finite.size());
  index_.resize(finite.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t p = 0; p < finite.size(); ++p) {
    const std::uint32_t slot = fill[cell_of_point[p]]++;
    points_m_[slot] = positions_m[finite[p]];
    index_[slot] = finite[p];
  }
}

long UniformGrid::cell_of(double x, int axis) const {
  const double f = std::floor((x - origin_m_[axis]) / cell_size_m_);
  return static_cast<long>(std::clamp(f, -kFarCell, kFarCell));
}

void UniformGrid::scan(long cx, long cy, long cz, const Vec3& centre_m, double radius_m,
                       std::vector<GridHit>& out) const {
  const std::size_t c = static_cast<std::size_t>((cz * cells_[1] + cy) * cells_[0] + cx);
  for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
    const double d = (points_m_[s] - centre_m).norm();
    if (d <= radius_m) out.push_back({d, index_[s]});
  }
}

void UniformGrid::scan_aside(const Vec3& centre_m, double radius_m, std::vector<GridHit>& out) const {
  for (std::size_t s = 0; s < aside_m_.size(); ++s) {
    const double d = (aside_m_[s] - centre_m).norm();
    if (d <= radius_m) out.push_back({d, aside_index_[s]});
  }
}

void UniformGrid::scan_all(const Vec3& centre_m, double radius_m, std::vector<GridHit>& out) const {
  for (long z = 0; z < cells_[2]; ++z)
    for (long y = 0; y < cells_[1]; ++y)
      for (long x = 0; x < cells_[0]; ++x) scan(x, y, z, centre_m, radius_m, out);
  scan_aside(centre_m, radius_m, out);
}

void UniformGrid::within(const Vec3& centre_m, double radius_m, std::vector<GridHit>& out) const {
  out.clear();
  if (!(radius_m >= 0.0)) return;
  if (!centre_m.allFinite()) return scan_all(centre_m, radius_m, out);  // inf: some may be within inf
  scan_aside(centre_m, radius_m, out);
  if (points_m_.empty()) return;
  const double reach_m = radius_m + kCellSlack * cell_size_m_;
  long lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0L, cell_of(centre_m[a] - reach_m, a));
    hi[a] = std::min(cells_[a] - 1, cell_of(centre_m[a] + reach_m, a));
    if (lo[a] > hi[a]) return;
  }
  for (long z = lo[2]; z <= hi[2]; ++z)
    for (long y = lo[1]; y <= hi[1]; ++y)
      for (long x = lo[0]; x <= hi[0]; ++x) scan(x, y, z, centre_m, radius_m, out);
}

void UniformGrid::nearest(const Vec3& centre_m, std::size_t k, std::vector<GridHit>& out, double radius_m) const {
  out.clear();
  if (k == 0 || !(radius_m >= 0.0)) return;
  auto kth_distance = [&] {
    std::nth_element(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(k - 1), out.end(),
                     [](const GridHit& a, const GridHit& b) { return a.distance_m < b.distance_m; });
    return out[k - 1].distance_m;
  };
  auto keep_k_nearest = [&] {
    if (out.size() < k) return;  // every point within radius_m
    const double bound_m = kth_distance();
    std::erase_if(out, [&](const GridHit& h) { return h.distance_m > bound_m; });
  };
  if (!centre_m.allFinite() || points_m_.empty()) {
    scan_all(centre_m, radius_m, out);
    return keep_k_nearest();
  }
  scan_aside(centre_m, radius_m, out);  // inf away (NaN: never within)
  const long c0[3] = {cell_of(centre_m.x(), 0), cell_of(centre_m.y(), 1), cell_of(centre_m.z(), 2)};
  // Rings of cells at Chebyshev distance r around the centre's cell. After ring r every point
  // nearer than r cells has been seen, so the search stops once the k-th nearest seen is that near.
  // A centre outside the grid starts at the first ring that reaches it; one so far out that its
  // cell index was clamped (kFarCell cells away) is compared with every point instead.
  long first_ring = 0;
  bool clamped = false;
  for (int a = 0; a < 3; ++a) {
    first_ring = std::max({first_ring, -c0[a], c0[a] - (cells_[a] - 1)});
    clamped = clamped || std::abs(c0[a]) >= static_cast<long>(kFarCell);
  }
  if (clamped) {
    out.clear();
    scan_all(centre_m, radius_m, out);
    return keep_k_nearest();
  }
  for (long r = first_ring;; ++r) {
    long lo[3], hi[3];
    bool overlaps = true, covers_all = true;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0L, c0[a] - r);
      hi[a] = std::min(cells_[a] - 1, c0[a] + r);
      overlaps = overlaps && lo[a] <= hi[a];
      covers_all = covers_all && c0[a] - r <= 0 && c0[a] + r >= cells_[a] - 1;
    }
    if (overlaps) {
      for (long z = lo[2]; z <= hi[2]; ++z)
        for (long y = lo[1]; y <= hi[1]; ++y)
          for (long x = lo[0]; x <= hi[0]; ++x) {
            const long ring = std::max({std::abs(x - c0[0]), std::abs(y - c0[1]), std::abs(z - c0[2])});
            if (ring == r) scan(x, y, z, centre_m, radius_m, out);
          }
    }
    const double covered_m = (static_cast<double>(r) - kCellSlack) * cell_size_m_;
    if (covers_all || covered_m >= radius_m) break;
    if (out.size() >= k && kth_distance() <= covered_m) break;
  }
  keep_k_nearest();
}

}  // namespace flock::core
