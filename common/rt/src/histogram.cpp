#include "hexnav/rt/histogram.hpp"

#include "hexnav/rt/percentiles.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>

namespace hexnav::rt {

int LatencyHistogram::bucket_of(std::uint64_t ns) noexcept {
  if (ns < static_cast<std::uint64_t>(kSub)) return static_cast<int>(ns);
  int e = 63 - std::countl_zero(ns);  // >= kSubBits
  if (e > kMaxExponent) return kBuckets - 1;
  const auto sub = static_cast<int>((ns >> (e - kSubBits)) - static_cast<std::uint64_t>(kSub));
  return kSub + (e - kSubBits) * kSub + sub;
}

double LatencyHistogram::bucket_middle_ns(int bucket) noexcept {
  if (bucket < kSub) return static_cast<double>(bucket);
  const int e = (bucket - kSub) / kSub + kSubBits;
  const int sub = (bucket - kSub) % kSub;
  const double width = std::ldexp(1.0, e - kSubBits);
  const double low = static_cast<double>(kSub + sub) * width;
  return low + width / 2.0;
}

void LatencyHistogram::record(std::int64_t ns) noexcept {
  const std::uint64_t v = ns < 0 ? 0 : static_cast<std::uint64_t>(ns);
  ++counts_[static_cast<std::size_t>(bucket_of(v))];
  ++count_;
  sum_ns_ += v;
  max_ns_ = std::max(max_ns_, v);
}

void LatencyHistogram::reset() noexcept {
  counts_.fill(0);
  count_ = 0;
  sum_ns_ = 0;
  max_ns_ = 0;
}

double LatencyHistogram::mean_us() const noexcept {
  return count_ == 0 ? 0.0 : static_cast<double>(sum_ns_) / static_cast<double>(count_) / 1e3;
}

double LatencyHistogram::percentile_us(double q) const noexcept {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const auto target = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += counts_[static_cast<std::size_t>(b)];
    if (seen >= target) return std::min(bucket_middle_ns(b), static_cast<double>(max_ns_)) / 1e3;
  }
  return max_us();
}

SlidingWindow::SlidingWindow(int capacity)
    : capacity_(capacity), values_(new float[static_cast<std::size_t>(capacity)]()),
      scratch_(new float[static_cast<std::size_t>(capacity)]()) {
  assert(capacity > 0);
}

void SlidingWindow::add(float us) noexcept {
  values_[static_cast<std::size_t>(next_)] = us;
  next_ = (next_ + 1) % capacity_;
  filled_ = std::min(filled_ + 1, capacity_);
}

float SlidingWindow::percentile(double q) const noexcept {
  if (filled_ == 0) return 0.0F;
  float* s = scratch_.get();
  std::copy(values_.get(), values_.get() + filled_, s);
  const auto k = static_cast<std::ptrdiff_t>(quantile_index(static_cast<std::size_t>(filled_), q));
  std::nth_element(s, s + k, s + filled_);
  return s[k];
}

}  // namespace hexnav::rt
