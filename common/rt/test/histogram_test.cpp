#include "hexnav/rt/histogram.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

using namespace hexnav::rt;

TEST_CASE("the latency histogram's percentiles are within 1.6 % of the exact ones", "[rt][timing]") {
  LatencyHistogram h;
  CHECK(h.percentile_us(0.5) == 0.0);
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> d(9.0, 1.0);  // ~8 us median, long tail
  std::vector<double> v;
  for (int i = 0; i < 20000; ++i) {
    const auto ns = static_cast<std::int64_t>(d(rng));
    h.record(ns);
    v.push_back(static_cast<double>(ns) / 1e3);
  }
  std::sort(v.begin(), v.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = v[static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1];
    INFO(q);
    CHECK(h.percentile_us(q) == Approx(exact).epsilon(0.016));
  }
  CHECK(h.max_us() == v.back());
  CHECK(h.count() == 20000);
  double sum = 0;
  for (double x : v) sum += x;
  CHECK(h.mean_us() == Approx(sum / static_cast<double>(v.size())));
  h.record(-5);                   // a clock step backwards counts as 0
  h.record(5'000'000'000'000LL);  // beyond the last bucket: clamped, max exact
  CHECK(h.max_us() == 5e9);
  for (int b = 0; b < LatencyHistogram::kBuckets - 1; ++b) {
    // Buckets are contiguous and ordered.
    REQUIRE(LatencyHistogram::bucket_middle_ns(b) < LatencyHistogram::bucket_middle_ns(b + 1));
  }
  CHECK(LatencyHistogram::bucket_of(63) == 63);
  CHECK(LatencyHistogram::bucket_of(64) == 64);
  CHECK(LatencyHistogram::bucket_of(127) == 127);
  CHECK(LatencyHistogram::bucket_of(128) == 128);
}

TEST_CASE("the sliding window keeps the last N values and gives exact order statistics", "[rt][timing]") {
  SlidingWindow w(100);
  CHECK(w.percentile(0.5) == 0.0F);
  for (int i = 1; i <= 50; ++i) w.add(static_cast<float>(i));
  CHECK(w.size() == 50);
  CHECK(w.percentile(0.0) == 1.0F);
  CHECK(w.percentile(1.0) == 50.0F);
  for (int i = 51; i <= 250; ++i) w.add(static_cast<float>(i));
  CHECK(w.size() == 100);
  CHECK(w.percentile(0.0) == 151.0F);  // only the last 100
  CHECK(w.percentile(0.5) == 200.0F);  // sorted[49.5 -> 49]
  CHECK(w.percentile(0.99) == 249.0F);
}

