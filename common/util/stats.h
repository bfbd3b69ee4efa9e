#pragma once
// Order statistics of a sample, one convention for the whole project:
//
//   percentile q (0..1) of n sorted values = linear interpolation between
//   the closest ranks at position q * (n - 1) (numpy's default, Hyndman &
//   Fan type 7): p50 of {1, 2, 3, 4} is 2.5, p100 the maximum, p0 the
//   minimum. q outside 0..1 is clamped. An empty sample has NaN.
//
// Infinite values are ordered like any other (+inf counts as the largest):
// a percentile that lands exactly on a rank, or between two equal values,
// is that value, so {1, inf, inf} has p50 = inf rather than inf - inf.
//
// percentile() and median() take no NaN (it has no place in the order);
// summarize() drops non-finite values first (a frame without a measurement
// is NaN) and reports how many were kept.
#include <cstddef>
#include <vector>

namespace stickies::stats {

/// The q-percentile (0..1) of `sorted`, which must be sorted ascending.
double percentileOfSorted(const std::vector<double>& sorted, double q);

/// The q-percentile (0..1) of `values`, in any order.
double percentile(std::vector<double> values, double q);

/// percentile(values, 0.5): the mean of the two middle values for an even count.
double median(std::vector<double> values);

/// Summary of the finite values of a sample; every field NaN when none is finite.
struct Summary {
  size_t n = 0;  ///< finite values kept
  double mean = 0, p50 = 0, p95 = 0, p99 = 0, max = 0;
};
/// The mean is summed in ascending order: the same bits whatever order the values came in.
Summary summarize(std::vector<double> values);

}  // namespace stickies::stats
