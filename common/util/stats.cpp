#include "util/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace stickies::stats {

double percentileOfSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(sorted.size() - 1, lo + 1);
  const double w = pos - static_cast<double>(lo);
  // On a rank or between equal values: that value (no inf - inf).
  if (w == 0.0 || sorted[lo] == sorted[hi]) return sorted[lo];
  return sorted[lo] + w * (sorted[hi] - sorted[lo]);
}

double percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return percentileOfSorted(values, q);
}

double median(std::vector<double> values) { return percentile(std::move(values), 0.5); }

Summary summarize(std::vector<double> values) {
  Summary s;
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
               values.end());
  s.n = values.size();
  if (values.empty()) {
    s.mean = s.p50 = s.p95 = s.p99 = s.max = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  std::sort(values.begin(), values.end());
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  s.p50 = percentileOfSorted(values, 0.50);
  s.p95 = percentileOfSorted(values, 0.95);
  s.p99 = percentileOfSorted(values, 0.99);
  s.max = values.back();
  return s;
}

}  // namespace stickies::stats
