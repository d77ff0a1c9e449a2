#pragma once

// One definition of "the p-th percentile of a sample" for every report hexnav prints (hexnav
// fly's cycle times, the simulator's latency and jitter, the executive's status window): the
// sorted sample at index floor(q * (n - 1)), no interpolation, so reports of the same values agree
// to the last digit.

#include <cstddef>
#include <span>
#include <vector>

namespace hexnav::rt {

// Index of the q-quantile (q clamped to [0, 1]) in a sorted sample of n > 0 values.
std::size_t quantile_index(std::size_t n, double q) noexcept;

// The q-quantile of an already sorted sample; 0 when empty.
double quantile_sorted(std::span<const double> sorted, double q) noexcept;

struct Percentiles {
  long count = 0;
  double p50 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
  double mean = 0.0;
};

// Sorts `values` (taken by value: the caller's stays as it was) and summarises them.
Percentiles percentiles(std::vector<double> values);

}  // namespace hexnav::rt
