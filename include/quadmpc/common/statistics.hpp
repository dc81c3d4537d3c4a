#pragma once
// Order statistics of measured samples, defined once (summaries and benchmarks).
#include <algorithm>
#include <cmath>
#include <vector>

namespace quadmpc {

/// The p-quantile (p in [0, 1]) with linear interpolation between the closest ranks (numpy's
/// default): v sorted, index p (n - 1). 0 for no samples.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace quadmpc
