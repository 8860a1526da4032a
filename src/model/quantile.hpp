// Quantiles of samples, linear between order statistics (numpy's default).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace ctap {

// The q-quantile (0 <= q <= 1) of v; NaN when v is empty.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace ctap
