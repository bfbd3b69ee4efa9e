// util/stats.h: the one percentile convention (linear between closest
// ranks at q * (n - 1)) and the summary the analysis reports.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "util/stats.h"

using namespace stickies;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

TEST(Stats, PercentileInterpolatesBetweenClosestRanks) {
  EXPECT_DOUBLE_EQ(stats::percentileOfSorted({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(stats::percentileOfSorted({1, 2, 3, 4}, 1.0), 4);
  EXPECT_DOUBLE_EQ(stats::percentileOfSorted({1, 2, 3, 4}, 0.0), 1);
  EXPECT_DOUBLE_EQ(stats::percentileOfSorted({5}, 0.95), 5);
  // numpy.percentile(range(0, 101), 95) == 95; of [0, 10, 20, 30]: 28.5.
  std::vector<double> hundred;
  for (int i = 0; i <= 100; ++i) hundred.push_back(i);
  EXPECT_DOUBLE_EQ(stats::percentileOfSorted(hundred, 0.95), 95);
  EXPECT_DOUBLE_EQ(stats::percentileOfSorted({0, 10, 20, 30}, 0.95), 28.5);
  EXPECT_DOUBLE_EQ(stats::percentileOfSorted({0, 10, 20, 30}, 0.99), 29.7);
}

TEST(Stats, PercentileSortsItsCopyAndClampsQ) {
  EXPECT_DOUBLE_EQ(stats::percentile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(stats::percentile({4, 1, 3, 2}, 1.5), 4);
  EXPECT_DOUBLE_EQ(stats::percentile({4, 1, 3, 2}, -1), 1);
}

TEST(Stats, EmptySampleIsNaN) {
  EXPECT_TRUE(std::isnan(stats::percentile({}, 0.5)));
  EXPECT_TRUE(std::isnan(stats::median({})));
  const stats::Summary s = stats::summarize({});
  EXPECT_EQ(s.n, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.p50));
  EXPECT_TRUE(std::isnan(s.p99));
  EXPECT_TRUE(std::isnan(s.max));
}

TEST(Stats, MedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
  EXPECT_DOUBLE_EQ(stats::median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(stats::median({4, 1, 3, 2}), 2.5);
}

// A bail-out counts as +inf in the evaluation's median: on a rank or
// between two infinities the answer is inf, not inf - inf = NaN.
TEST(Stats, InfinityIsTheLargestValueNotNaN) {
  EXPECT_EQ(stats::median({1, kInf, kInf}), kInf);
  EXPECT_EQ(stats::median({1, 2, kInf, kInf}), kInf);
  EXPECT_EQ(stats::median({1, 2, kInf}), 2);
  EXPECT_EQ(stats::percentile({1, kInf}, 0.5), kInf);
}

TEST(Stats, SummaryDropsNonFiniteValues) {
  const stats::Summary nan_one_three = stats::summarize({NAN, 1, 3});
  EXPECT_EQ(nan_one_three.n, 2u);
  EXPECT_DOUBLE_EQ(nan_one_three.mean, 2);
  const stats::Summary s = stats::summarize({NAN, 1, 3, kInf});
  EXPECT_EQ(s.n, 2u);
  EXPECT_DOUBLE_EQ(s.mean, 2);
  EXPECT_DOUBLE_EQ(s.p50, 2);
  EXPECT_DOUBLE_EQ(s.p95, 2.9);
  EXPECT_DOUBLE_EQ(s.p99, 2.98);
  EXPECT_DOUBLE_EQ(s.max, 3);
}

// The report must not depend on the order messages arrived in.
TEST(Stats, SummaryIsTheSameBitsInAnyOrder) {
  const std::vector<double> a = {0.1, 0.7, 1e-9, 3.3, 0.2, 1e9, 0.3};
  std::vector<double> b(a.rbegin(), a.rend());
  const stats::Summary x = stats::summarize(a), y = stats::summarize(b);
  EXPECT_EQ(x.mean, y.mean);
  EXPECT_EQ(x.p95, y.p95);
  EXPECT_EQ(x.max, 1e9);
}
