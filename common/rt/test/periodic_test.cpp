#include "hexnav/rt/periodic.hpp"

#include <catch2/catch.hpp>

#include "hexnav/rt/percentiles.hpp"
#include "hexnav/rt/realtime.hpp"

using namespace hexnav::rt;

// The overrun policy is pure arithmetic on the deadlines: tested with finish() times chosen by
// the test, so no assertion depends on how long the machine took to wake up.
TEST_CASE("releases fall on absolute deadlines and never run before them", "[rt][periodic]") {
  const std::int64_t period = 2'000'000;  // 2 ms
  PeriodicDeadline p(period);
  const std::int64_t t0 = monotonic_ns();
  p.start(t0);
  for (std::uint64_t k = 0; k < 5; ++k) {
    const Release r = p.wait();
    CHECK(r.index == k);
    CHECK(r.deadline_ns == t0 + static_cast<std::int64_t>(k) * period);
    CHECK(r.wake_ns >= r.deadline_ns);  // clock_nanosleep(TIMER_ABSTIME) never wakes early
    CHECK(r.jitter_ns() >= 0);
    CHECK_FALSE(p.finish(r.deadline_ns + period / 2));  // work well inside the period
  }
  CHECK(p.overruns() == 0);
  CHECK(p.skipped() == 0);
  CHECK(p.next_deadline_ns() == t0 + 5 * period);
}

TEST_CASE("work past the next release is one overrun and skips every release it missed", "[rt][periodic]") {
  const std::int64_t period = 1'000'000'000;  // 1 s: the test never sleeps through one
  PeriodicDeadline p(period);
  p.start(0);  // long past: wait() returns at once
  Release r = p.wait();
  CHECK(r.deadline_ns == 0);
  // Ends 2.5 periods after release 0: releases 1 and 2 were missed, release 3 is next.
  CHECK(p.finish(2 * period + period / 2));
  CHECK(p.overruns() == 1);
  CHECK(p.skipped() == 2);
  CHECK(p.next_deadline_ns() == 3 * period);
  r = p.wait();
  CHECK(r.index == 3);
  CHECK(r.deadline_ns == 3 * period);
  // Ending exactly at the next release is on time.
  CHECK_FALSE(p.finish(4 * period));
  CHECK(p.overruns() == 1);
}

TEST_CASE("catching up runs the missed releases back to back on their own deadlines", "[rt][periodic]") {
  const std::int64_t period = 1'000'000'000;
  PeriodicDeadline p(period, OverrunPolicy::catch_up);
  p.start(0);
  (void)p.wait();
  CHECK(p.finish(2 * period + period / 2));  // an overrun, nothing skipped
  CHECK(p.overruns() == 1);
  CHECK(p.skipped() == 0);
  const Release r1 = p.wait();  // due long ago: at once
  CHECK(r1.index == 1);
  CHECK(r1.deadline_ns == period);
  CHECK(p.wait().deadline_ns == 2 * period);
}

TEST_CASE("a new period applies from the next release on", "[rt][periodic]") {
  PeriodicDeadline p(100);
  p.start(0);
  (void)p.wait();  // release 0 at 0; next at 100
  p.set_period(300);
  CHECK(p.period_ns() == 300);
  CHECK(p.next_deadline_ns() == 300);
  (void)p.wait();
  CHECK(p.next_deadline_ns() == 600);
}

TEST_CASE("percentiles are the sorted sample at q times n - 1, as every report prints them", "[rt][percentiles]") {
  CHECK(quantile_index(0, 0.5) == 0);
  CHECK(quantile_index(1, 0.99) == 0);
  CHECK(quantile_index(100, 0.5) == 49);
  CHECK(quantile_index(100, 0.99) == 98);
  CHECK(quantile_index(100, 2.0) == 99);
  CHECK(quantile_index(100, -1.0) == 0);
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);  // unsorted on purpose
  const Percentiles p = percentiles(v);
  CHECK(p.count == 100);
  CHECK(p.p50 == 50.0);
  CHECK(p.p99 == 99.0);
  CHECK(p.max == 100.0);
  CHECK(p.mean == Approx(50.5));
  CHECK(v.front() == 100.0);  // the caller's sample is left as it was
  const Percentiles none = percentiles({});
  CHECK(none.count == 0);
  CHECK(none.p99 == 0.0);
}
