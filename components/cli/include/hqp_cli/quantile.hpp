// Nearest-rank quantiles of measured figures (latencies, solve times), as the tools print them:
// the smallest sample with at least a share p of the samples at or below it (p = 1: the maximum).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace hqp::cli {

/// The quantile p in [0, 1] of samples sorted ascending; NaN when there are none.
inline double quantileSorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return NAN;
  if (p <= 0) return sorted.front();
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(rank, 1)) - 1];
}

/// The same of unsorted samples (sorts a copy).
inline double quantile(std::vector<double> samples, double p) {
  std::sort(samples.begin(), samples.end());
  return quantileSorted(samples, p);
}

/// The three figures the tools print of a latency series: median, p99 and max (NaN when empty).
struct Summary {
  double median = NAN, p99 = NAN, max = NAN;
  std::size_t n = 0;
};
inline Summary summarize(std::vector<double> samples) {
  Summary s;
  s.n = samples.size();
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  s.median = quantileSorted(samples, 0.5);
  s.p99 = quantileSorted(samples, 0.99);
  s.max = samples.back();
  return s;
}

}  // namespace hqp::cli
