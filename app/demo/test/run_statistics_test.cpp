#include "app/demo/run_statistics.hpp"

#include <gtest/gtest.h>

namespace hitch::demo {
namespace {

TEST(RunStatisticsTest, ErrorStatisticsKeepMeanMaxAndCount) {
  ErrorStatistics stats;
  for (double e : {0.1, 0.4, 0.2, 0.3}) stats.add(e);
  EXPECT_NEAR(stats.mean_m, 0.25, 1e-15);
  EXPECT_EQ(stats.max_m, 0.4);
  EXPECT_EQ(stats.samples, 4);
}

TEST(RunStatisticsTest, TimingSummaryIsMedianNearestRankP99AndMax) {
  TimingSamples samples(200);
  for (int i = 100; i >= 1; --i) samples.add(i);
  const TimingSummary summary = samples.summary();
  EXPECT_EQ(summary.median_us, 50.5);
  EXPECT_EQ(summary.p99_us, 99.0);
  EXPECT_EQ(summary.max_us, 100.0);
  EXPECT_EQ(summary.samples, 100);
}

TEST(RunStatisticsTest, TimingSamplesBeyondTheReservedCapacityAreDropped) {
  TimingSamples samples(3);
  for (double t : {1.0, 2.0, 3.0, 1000.0}) samples.add(t);
  EXPECT_EQ(samples.summary().samples, 3);
  EXPECT_EQ(samples.summary().max_us, 3.0);
}

TEST(RunStatisticsTest, EmptyTimingSummaryIsZero) {
  EXPECT_EQ(TimingSamples(4).summary().samples, 0);
}

}  // namespace
}  // namespace hitch::demo
