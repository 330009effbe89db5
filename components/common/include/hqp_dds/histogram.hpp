// Quantiles of a histogram of counts: the control loops count into fixed buckets (no
// allocation, no logging per cycle) and summarise at exit.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace hqp::stats {

/// Index of the bucket holding the q-quantile (rank ceil(q total), at least 1) of the
/// `total` samples counted in counts[0..n); n - 1 when the counts fall short of it.
template <typename Count>
std::size_t quantileBucket(const Count* counts, std::size_t n, std::uint64_t total, double q) {
  const std::uint64_t rank =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(q * static_cast<double>(total) + 0.999999));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < n; ++b)
    if ((seen += counts[b]) >= rank) return b;
  return n - 1;
}

}  // namespace hqp::stats
