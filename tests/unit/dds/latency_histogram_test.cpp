// app::LatencyHistogram: whole-run percentiles in bounded memory, and exact late / too-late
// counts. Expected values by hand: the bins are 1 % wide, so a percentile is the sample's value to
// within 1 %.
#include "flock/common/app/latency_histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flock::app {
namespace {

TEST(LatencyHistogram, NoSampleIsNotMeasured) {
  const LatencyHistogram h;
  EXPECT_TRUE(std::isnan(h.percentile(0.5)));
  EXPECT_EQ(h.count(), 0u);
}

TEST(LatencyHistogram, PercentilesOfOneToTenThousandAreWithinOnePercent) {
  LatencyHistogram h;
  for (int us = 10000; us >= 1; --us) h.add(us);  // order does not matter
  EXPECT_EQ(h.count(), 10000u);
  // The q-quantile of 1..10000 is the ceil(q * 10000)-th smallest: 5000, 9900, 9990, 10000.
  EXPECT_NEAR(h.percentile(0.50), 5000.0, 50.0);
  EXPECT_NEAR(h.percentile(0.99), 9900.0, 99.0);
  EXPECT_NEAR(h.percentile(0.999), 9990.0, 99.9);
  EXPECT_NEAR(h.percentile(1.0), 10000.0, 100.0);
  EXPECT_NEAR(h.percentile(0.0), 1.0, 0.01);
}

TEST(LatencyHistogram, OutOfRangeValuesLandInTheEndBinsAndNanIsIgnored) {
  LatencyHistogram h;
  h.add(0.001);
  h.add(-5.0);
  h.add(1e12);
  h.add(std::nan(""));
  EXPECT_EQ(h.count(), 3u);
  EXPECT_NEAR(h.percentile(0.5), 1.0, 0.01);  // two of three at the bottom
  EXPECT_GT(h.percentile(1.0), 0.99 * LatencyHistogram::kHighest_us);
}

TEST(LatencyHistogram, LateAndTooLateAreCountedExactlyAtTheirThresholds) {
  // A 50 ms period: late above min(0.2 * 50 ms, 5 ms) = 5 ms, too late above 50 ms.
  LatencyHistogram h = periodic_latency_histogram(0.05);
  for (double us : {4999.0, 5000.0, 5001.0, 49999.0, 50000.0, 50001.0, 1e6}) h.add(us);
  EXPECT_EQ(h.late(), 5u);      // 5001, 49999, 50000, 50001, 1e6
  EXPECT_EQ(h.too_late(), 2u);  // 50001, 1e6
  // A 10 ms period: late above 2 ms.
  LatencyHistogram fast = periodic_latency_histogram(0.01);
  fast.add(2001.0);
  fast.add(1999.0);
  EXPECT_EQ(fast.late(), 1u);
}

}  // namespace
}  // namespace flock::app
