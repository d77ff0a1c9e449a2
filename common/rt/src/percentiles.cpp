#include "hexnav/rt/percentiles.hpp"

#include <algorithm>

namespace hexnav::rt {

std::size_t quantile_index(std::size_t n, double q) noexcept {
  if (n == 0) return 0;
  q = std::clamp(q, 0.0, 1.0);
  return static_cast<std::size_t>(q * static_cast<double>(n - 1));
}

double quantile_sorted(std::span<const double> sorted, double q) noexcept {
  return sorted.empty() ? 0.0 : sorted[quantile_index(sorted.size(), q)];
}

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = static_cast<long>(v.size());
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.p50 = quantile_sorted(v, 0.5);
  p.p99 = quantile_sorted(v, 0.99);
  p.max = v.back();
  double sum = 0.0;
  for (double x : v) sum += x;
  p.mean = sum / static_cast<double>(v.size());
  return p;
}

}  // namespace hexnav::rt
