// WorkerPool (src/ant_colony.hpp): every run does all its work exactly once, whichever workers
// join it, and the pool survives many short runs and its own destruction mid-sleep (this file
// runs under TSan too: label concurrency).
#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "../src/ant_colony.hpp"

using hexnav::planner::detail::WorkerPool;

TEST_CASE("WorkerPool runs do every item exactly once, whichever workers join", "[worker_pool]") {
  for (const int threads : {1, 2, 4}) {
    CAPTURE(threads);
    WorkerPool pool(threads);
    REQUIRE(pool.size() == threads);
    constexpr int kItems = 64;
    constexpr int kRuns = 2000;
    std::vector<std::uint32_t> done(kItems, 0);
    std::atomic<int> next{0};
    std::array<std::atomic<int>, 8> calls{};
    auto job = [&](int index) {
      calls[static_cast<std::size_t>(index)].fetch_add(1, std::memory_order_relaxed);
      for (;;) {
        const int k = next.fetch_add(1, std::memory_order_relaxed);
        if (k >= kItems) return;
        ++done[static_cast<std::size_t>(k)];  // a data race (TSan) if two runs overlapped
      }
    };
    for (int run = 0; run < kRuns; ++run) {
      next.store(0, std::memory_order_relaxed);
      pool.run(job);
      // run() returned: every item of this run is done, and nobody is still inside it.
      REQUIRE(next.load() >= kItems);
    }
    for (const auto d : done) CHECK(d == static_cast<std::uint32_t>(kRuns));
    CHECK(calls[0].load() == kRuns);  // the caller takes part in every run
    int worker_calls = 0;
    for (int i = 1; i < threads; ++i) worker_calls += calls[static_cast<std::size_t>(i)].load();
    CHECK(pool.runs() == static_cast<std::uint64_t>(kRuns));
    CHECK(pool.joined() == static_cast<std::uint64_t>(worker_calls));
    CHECK(worker_calls <= kRuns * (threads - 1));  // a worker joins a run at most once
  }
}

TEST_CASE("WorkerPool waits for a worker that joined and is still working", "[worker_pool]") {
  // The worker that joins takes its time; run() must not return before it has finished.
  WorkerPool pool(2);
  std::atomic<int> finished{0};
  int joined_runs = 0;
  for (int run = 0; run < 200; ++run) {
    finished.store(0);
    std::atomic<bool> worker_in{false};
    auto job = [&](int index) {
      if (index == 1) {
        worker_in.store(true);
        volatile double x = 0.0;
        for (int k = 0; k < 20000; ++k) x = x + 1.0;
      }
      finished.fetch_add(1);
    };
    pool.run(job);
    const bool in = worker_in.load();
    joined_runs += in ? 1 : 0;
    CHECK(finished.load() == (in ? 2 : 1));
  }
  CHECK(pool.joined() == static_cast<std::uint64_t>(joined_runs));
}

TEST_CASE("WorkerPool is destroyed cleanly with sleeping and never-used workers", "[worker_pool]") {
  for (int k = 0; k < 50; ++k) {
    WorkerPool unused(3);  // workers spin, sleep, and are stopped without a run
    WorkerPool used(2);
    int calls = 0;
    auto job = [&](int index) {
      if (index == 0) ++calls;
    };
    used.run(job);
    CHECK(calls == 1);
  }
}
