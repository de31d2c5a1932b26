#pragma once
// A run's timing figure (latency of one hop, a step's duration) in bounded memory: log-spaced
// bins, 1 % wide, from 1 µs to 100 s, so any percentile of millions of samples is known to within
// 1 % of its value, however long the process runs (the status files report p50/p99/p99.9 of the
// whole run). Values below 1 µs count in the first bin, above 100 s in the last; NaN is ignored.
// It also counts samples above two fixed thresholds exactly, the way iRobot's ros2-performance
// counts late and too-late samples.

#include "flock/common/app/status_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace flock::app {

class LatencyHistogram {
 public:
  static constexpr double kLowest_us = 1.0;
  static constexpr double kHighest_us = 100e6;
  static constexpr double kRatio = 1.01;  ///< upper edge / lower edge of a bin
  static inline const std::size_t kBins =
      static_cast<std::size_t>(std::ceil(std::log(kHighest_us / kLowest_us) / std::log(kRatio)));

  /// late_us / too_late_us: count the samples strictly above each (infinity: count none).
  explicit LatencyHistogram(double late_us = std::numeric_limits<double>::infinity(),
                            double too_late_us = std::numeric_limits<double>::infinity())
      : late_us_(late_us), too_late_us_(too_late_us), counts_(kBins, 0) {}

  void add(double us) {
    if (std::isnan(us)) return;
    ++counts_[bin_of(us)];
    ++total_;
    late_ += us > late_us_ ? 1 : 0;
    too_late_ += us > too_late_us_ ? 1 : 0;
  }
  [[nodiscard]] std::uint64_t count() const { return total_; }
  [[nodiscard]] std::uint64_t late() const { return late_; }
  [[nodiscard]] std::uint64_t too_late() const { return too_late_; }
  [[nodiscard]] double late_threshold_us() const { return late_us_; }
  [[nodiscard]] double too_late_threshold_us() const { return too_late_us_; }

  /// The q-quantile (0 ≤ q ≤ 1): the geometric middle of the bin holding the ⌈q·count⌉-th smallest
  /// sample (within 0.5 % of it); NaN (not measured) when empty.
  [[nodiscard]] double percentile(double q) const {
    if (total_ == 0) return std::numeric_limits<double>::quiet_NaN();
    const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total_))));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < counts_.size(); ++b) {
      seen += counts_[b];
      if (seen >= rank) return kLowest_us * std::pow(kRatio, static_cast<double>(b) + 0.5);
    }
    return kHighest_us;
  }

 private:
  [[nodiscard]] static std::size_t bin_of(double us) {
    if (!(us > kLowest_us)) return 0;
    const auto b = static_cast<std::size_t>(std::log(us / kLowest_us) / std::log(kRatio));
    return std::min(b, kBins - 1);
  }

  double late_us_;
  double too_late_us_;
  std::vector<std::uint64_t> counts_;
  std::uint64_t total_ = 0;
  std::uint64_t late_ = 0;
  std::uint64_t too_late_ = 0;
};

/// Writes `<prefix>_p50`, `_p99`, `_p999` and `_samples` (and `_late`, `_too_late` when the
/// histogram has those thresholds) into a status file.
inline void set_percentiles(StatusFile& status, const std::string& prefix, const LatencyHistogram& h) {
  status.set(prefix + "_p50", h.percentile(0.50));
  status.set(prefix + "_p99", h.percentile(0.99));
  status.set(prefix + "_p999", h.percentile(0.999));
  status.set(prefix + "_samples", static_cast<double>(h.count()));
  if (std::isfinite(h.late_threshold_us())) status.set(prefix + "_late", static_cast<double>(h.late()));
  if (std::isfinite(h.too_late_threshold_us())) status.set(prefix + "_too_late", static_cast<double>(h.too_late()));
}

/// iRobot ros2-performance's thresholds for a periodic topic: late above min(0.2·period, 5 ms),
/// too late above one period.
[[nodiscard]] inline LatencyHistogram periodic_latency_histogram(double period_s) {
  return LatencyHistogram(std::min(0.2 * period_s, 0.005) * 1e6, period_s * 1e6);
}

}  // namespace flock::app
