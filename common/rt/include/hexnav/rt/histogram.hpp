#pragma once

// Timing of a periodic loop (the executive's, the simulator's): a whole-run histogram
// (p50/p99/max/mean of work time and jitter since start) and a sliding window (p50/p99 of the
// last ticks, for ExecutiveStatus).
// Both are sized at construction; record() and the queries never allocate.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace hexnav::rt {

// Log-linear histogram of durations in nanoseconds: exact below 64 ns, then 64 buckets per
// power of two (a bucket is at most 1/64 = 1.6 % of its value wide) up to 2^41 ns (36 min);
// longer durations fall into the last bucket. Percentiles report the bucket's middle, clamped
// to the exact maximum.
class LatencyHistogram {
 public:
  void record(std::int64_t ns) noexcept;
  void reset() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  double mean_us() const noexcept;
  double max_us() const noexcept { return static_cast<double>(max_ns_) / 1e3; }
  // The smallest recorded value v (to bucket precision) with at least q of the samples <= v;
  // 0 with no samples.
  double percentile_us(double q) const noexcept;

  static constexpr int kSubBits = 6;
  static constexpr int kSub = 1 << kSubBits;
  static constexpr int kMaxExponent = 40;
  static constexpr int kBuckets = kSub + (kMaxExponent - kSubBits + 1) * kSub;
  static int bucket_of(std::uint64_t ns) noexcept;
  static double bucket_middle_ns(int bucket) noexcept;

 private:
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::uint64_t sum_ns_ = 0;
  std::uint64_t max_ns_ = 0;
};

// The last `capacity` values (microseconds), with exact percentiles over them.
class SlidingWindow {
 public:
  explicit SlidingWindow(int capacity);
  void add(float us) noexcept;
  int size() const noexcept { return filled_; }
  int capacity() const noexcept { return capacity_; }
  // Exact order statistics of the window (rt::quantile_index: the sorted sample at
  // q * (n - 1), as every hexnav report); 0 when empty. Copies into a preallocated scratch buffer.
  float percentile(double q) const noexcept;

 private:
  int capacity_;
  std::unique_ptr<float[]> values_;
  std::unique_ptr<float[]> scratch_;
  int next_ = 0;
  int filled_ = 0;
};

}  // namespace hexnav::rt
