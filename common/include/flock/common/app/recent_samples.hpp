#pragma once
// The latest N samples of a timing figure (a ring), and their median: what a status file reports
// once a second. Bounded memory and O(N) per median, however long the process runs.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace flock::app {

class RecentSamples {
 public:
  explicit RecentSamples(std::size_t capacity = 1024) : capacity_(std::max<std::size_t>(capacity, 1)) {
    ring_.reserve(capacity_);
  }
  void add(double v) {
    if (ring_.size() < capacity_) {
      ring_.push_back(v);
    } else {
      ring_[next_] = v;
      next_ = (next_ + 1) % capacity_;
    }
  }
  std::size_t size() const { return ring_.size(); }
  /// The median of the samples held (the upper one of an even count); NaN (not measured) when none.
  double median() const {
    if (ring_.empty()) return std::numeric_limits<double>::quiet_NaN();
    scratch_ = ring_;
    const auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(scratch_.size() / 2);
    std::nth_element(scratch_.begin(), mid, scratch_.end());
    return *mid;
  }

 private:
  std::size_t capacity_;
  std::size_t next_ = 0;
  std::vector<double> ring_;
  mutable std::vector<double> scratch_;
};

}  // namespace flock::app
