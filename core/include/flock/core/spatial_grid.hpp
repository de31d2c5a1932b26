#pragma once
// A uniform grid over a set of points, so that neighbour queries over N vehicles cost O(N) in all
// instead of O(N²): the batch runner hands each follower only the states that can be among its k
// nearest (select_neighbours then picks from those, the one implementation of the rule), and the
// flight metrics find nearest-other distances and unsafe pairs with it.
//
// Both queries are exact: they return the same set as a scan of every point with the same
// distance (Vec3::norm of the difference) and the same comparison, whatever the cell size; the
// cell size only changes how many cells are visited. Points with a non-finite coordinate are kept
// aside and compared with every query (their distance is inf or NaN: within an infinite radius,
// or never); a non-finite centre is compared with every point.
//
// The cells are a dense array over the points' bounding box, sized so there are at most about 2
// cells per point (a requested cell that would make more is doubled until it fits), so a far
// outlier costs cell size, never memory. Queries are const and use only the caller's vectors, so
// threads may query one grid at once.

#include "flock/core/types.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace flock::core {

/// One point of a query result: its index in the indexed span and its distance to the centre.
struct GridHit {
  double distance_m = 0.0;
  std::uint32_t index = 0;
};

class UniformGrid {
 public:
  UniformGrid() = default;
  /// Indexes `positions_m` (copied). cell_size_m <= 0 or non-finite: about one point per cell.
  explicit UniformGrid(std::span<const Vec3> positions_m, double cell_size_m = 0.0);

  /// Every point with distance <= radius_m to `centre_m`, in no particular order.
  void within(const Vec3& centre_m, double radius_m, std::vector<GridHit>& out) const;

  /// Every point whose distance to `centre_m` is at most the k-th smallest one (ties included, so
  /// a selection that breaks ties by anything sees every contender) and at most radius_m; fewer
  /// than k points within radius_m: all of them. In no particular order. A centre that is itself indexed counts
  /// as one of the k (distance 0).
  void nearest(const Vec3& centre_m, std::size_t k, std::vector<GridHit>& out,
               double radius_m = std::numeric_limits<double>::infinity()) const;

  double cell_size_m() const { return cell_size_m_; }
  std::size_t size() const { return points_m_.size() + aside_m_.size(); }

 private:
  long cell_of(double x, int axis) const;
  void scan(long cx, long cy, long cz, const Vec3& centre_m, double radius_m, std::vector<GridHit>& out) const;
  void scan_aside(const Vec3& centre_m, double radius_m, std::vector<GridHit>& out) const;
  void scan_all(const Vec3& centre_m, double radius_m, std::vector<GridHit>& out) const;

  double cell_size_m_ = 1.0;
  Vec3 origin_m_ = Vec3::Zero();
  long cells_[3] = {0, 0, 0};               ///< cells per axis; 0: no point indexed
  std::vector<std::uint32_t> cell_start_;   ///< points of cell c: [cell_start_[c], cell_start_[c + 1])
  std::vector<Vec3> points_m_;              ///< sorted by cell
  std::vector<std::uint32_t> index_;        ///< the point's index in the indexed span
  std::vector<Vec3> aside_m_;               ///< the points with a non-finite coordinate
  std::vector<std::uint32_t> aside_index_;
};

}  // namespace flock::core
