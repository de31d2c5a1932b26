// app::RecentSamples: the status files' bounded timing windows. Expected values by hand.
#include "flock/common/app/recent_samples.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flock::app {
namespace {

TEST(RecentSamples, NoSampleIsNotMeasured) { EXPECT_TRUE(std::isnan(RecentSamples(4).median())); }

TEST(RecentSamples, MedianOfTheLatestOnly) {
  RecentSamples r(3);
  for (double v : {5.0, 1.0, 3.0}) r.add(v);
  EXPECT_EQ(r.median(), 3.0);  // {1, 3, 5}
  r.add(10.0);                 // replaces the oldest (5): {1, 3, 10}
  r.add(20.0);                 // replaces 1: {3, 10, 20}
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.median(), 10.0);
  RecentSamples even(4);
  for (double v : {4.0, 1.0, 3.0, 2.0}) even.add(v);
  EXPECT_EQ(even.median(), 3.0);  // the upper of {1, 2, 3, 4}'s middle pair
}

}  // namespace
}  // namespace flock::app
