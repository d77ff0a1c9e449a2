// The loop's statistics and the run's reports (run_stats.hpp). No domain.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "hexnav/executive/adapter/run_stats.hpp"

using namespace hexnav::executive::adapter;

TEST_CASE("run statistics: whole-run histograms, a window of the last ticks, overruns and skips", "[executive][stats]") {
  RunStatistics s(4);
  CycleSummary c = s.cycle();
  CHECK(c.cycles == 0);
  CHECK(c.window_ticks == 0);
  CHECK(c.p50_us == 0.0F);
  for (std::int64_t us : {1000, 2000, 3000, 40, 50, 60}) s.record_work(us * 1000);
  s.record_jitter(5'000);
  s.record_jitter(7'000);
  s.record_overrun(3);
  s.record_overrun(1);
  c = s.cycle();
  CHECK(c.cycles == 6);
  CHECK(c.window_ticks == 4);  // the last 4: 3000, 40, 50, 60 us
  CHECK(c.p50_us == 50.0F);
  CHECK(c.p99_us == 60.0F);    // sorted[floor(0.99 * 3)]
  CHECK(c.last_us == 60.0F);
  CHECK(c.max_us == 3000.0F);  // the whole run's
  CHECK(c.jitter_max_us == 7.0F);
  CHECK(c.jitter_p99_us == 5.0F);
  CHECK(c.overruns == 2);
  CHECK(s.skipped_releases() == 4);

  ServiceCounters counters;
  counters.rejected_paths = 2;
  counters.fallbacks = 5;
  const RunStats r = s.totals(true, false, counters);
  CHECK(r.cycles == 6);
  CHECK(r.overruns == 2);
  CHECK(r.skipped_releases == 4);
  CHECK(r.work_max_us == 3000.0);
  CHECK(r.work_mean_us == Approx((1000 + 2000 + 3000 + 40 + 50 + 60) / 6.0));
  CHECK(r.work_p50_us == Approx(60.0).epsilon(0.02));  // 3rd of 6, to bucket precision
  CHECK(r.jitter_p50_us == Approx(5.0).epsilon(0.02));
  CHECK(r.realtime_sched);
  CHECK_FALSE(r.memory_locked);
  CHECK(r.counters.rejected_paths == 2);
  CHECK(r.counters.fallbacks == 5);
}

namespace {

RunReport sample_report(LoopKind loop) {
  RunReport r;
  r.loop = loop;
  r.stats.cycles = 11469;
  r.stats.work_p50_us = 39.68;
  r.stats.work_p99_us = 362.5;
  r.stats.work_max_us = 751.9;
  r.stats.work_mean_us = 82.3;
  r.stats.jitter_p50_us = 77.04;
  r.stats.jitter_p99_us = 230.0;
  r.stats.jitter_max_us = 600.0;
  r.stats.realtime_sched = true;
  r.stats.counters.fallbacks = 4;
  r.stats.counters.rejected_missions = 1;
  r.fifo_requested = true;
  r.mlock_requested = true;
  r.speed = 1.0;
  r.period_s = 0.1;
  r.vehicle_id = 3;
  return r;
}

}  // namespace

TEST_CASE("run report: the exit line, in lockstep and in real time", "[executive][stats]") {
  CHECK(stats_text(sample_report(LoopKind::lockstep)) ==
        "11469 cycles (lockstep), 0 overruns, 0 releases skipped; work us p50 39.7 p99 362.5 max 751.9 mean 82.3; no jitter in "
        "lockstep; SCHED_FIFO granted, mlockall NOT granted; rejected: 0 states, 0 paths, 0 threats, 1 missions; 0 sync timeouts, 0 "
        "stale ticks, 4 fallbacks");
  RunReport rt = sample_report(LoopKind::realtime);
  rt.fifo_requested = false;
  CHECK_THAT(stats_text(rt), Catch::Contains("(realtime)") && Catch::Contains("; jitter us p50 77.0 p99 230.0 max 600.0; ") &&
                                 Catch::Contains("SCHED_FIFO not requested"));
}

TEST_CASE("run report: the --stats-json document", "[executive][stats]") {
  const nlohmann::json j = nlohmann::json::parse(stats_json(sample_report(LoopKind::lockstep)));
  CHECK(j["cycles"] == 11469);
  CHECK(j["work_us"]["p99"] == 362.5);
  CHECK(j["jitter_us"]["p50"] == 77.04);
  CHECK(j["jitter_measured"] == false);
  CHECK(j["realtime_sched"] == true);
  CHECK(j["memory_locked"] == false);
  CHECK(j["rejected"]["missions"] == 1);
  CHECK(j["fallbacks"] == 4);
  CHECK(j["loop"] == "lockstep");
  CHECK(j["period_s"] == 0.1);
  CHECK(j["vehicle_id"] == 3);
  CHECK(nlohmann::json::parse(stats_json(sample_report(LoopKind::realtime)))["jitter_measured"] == true);
}
