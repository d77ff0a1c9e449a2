#include "hexnav/executive/adapter/run_stats.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace hexnav::executive::adapter {

namespace {
float us(std::int64_t ns) { return static_cast<float>(static_cast<double>(ns) / 1e3); }
}  // namespace

RunStatistics::RunStatistics(int window_ticks) : work_window_(window_ticks), jitter_window_(window_ticks) {}

void RunStatistics::record_work(std::int64_t ns) noexcept {
  work_hist_.record(ns);
  last_work_us_ = us(ns);
  work_window_.add(last_work_us_);
}

void RunStatistics::record_jitter(std::int64_t ns) noexcept {
  jitter_hist_.record(ns);
  jitter_window_.add(us(ns));
}

void RunStatistics::record_overrun(std::uint64_t skipped) noexcept {
  ++overruns_;
  skipped_ += skipped;
}

CycleSummary RunStatistics::cycle() const noexcept {
  CycleSummary c;
  c.window_ticks = static_cast<std::uint32_t>(work_window_.size());
  c.cycles = work_hist_.count();
  c.overruns = overruns_;
  c.last_us = last_work_us_;
  c.p50_us = work_window_.percentile(0.5);
  c.p99_us = work_window_.percentile(0.99);
  c.max_us = static_cast<float>(work_hist_.max_us());
  c.jitter_p99_us = jitter_window_.percentile(0.99);
  c.jitter_max_us = static_cast<float>(jitter_hist_.max_us());
  return c;
}

RunStats RunStatistics::totals(bool realtime_sched, bool memory_locked, const ServiceCounters& counters) const noexcept {
  RunStats s;
  s.cycles = work_hist_.count();
  s.overruns = overruns_;
  s.skipped_releases = skipped_;
  s.work_p50_us = work_hist_.percentile_us(0.5);
  s.work_p99_us = work_hist_.percentile_us(0.99);
  s.work_max_us = work_hist_.max_us();
  s.work_mean_us = work_hist_.mean_us();
  s.jitter_p50_us = jitter_hist_.percentile_us(0.5);
  s.jitter_p99_us = jitter_hist_.percentile_us(0.99);
  s.jitter_max_us = jitter_hist_.max_us();
  s.realtime_sched = realtime_sched;
  s.memory_locked = memory_locked;
  s.counters = counters;
  return s;
}

std::string stats_text(const RunReport& r) {
  const RunStats& s = r.stats;
  const std::string jitter = r.loop == LoopKind::realtime
                                 ? fmt::format("jitter us p50 {:.1f} p99 {:.1f} max {:.1f}", s.jitter_p50_us, s.jitter_p99_us, s.jitter_max_us)
                                 : std::string("no jitter in lockstep");
  const auto privilege = [](bool requested, bool granted) { return !requested ? "not requested" : granted ? "granted" : "NOT granted"; };
  const ServiceCounters& c = s.counters;
  return fmt::format(
      "{} cycles ({}), {} overruns, {} releases skipped; work us p50 {:.1f} p99 {:.1f} max {:.1f} mean {:.1f}; {}; "
      "SCHED_FIFO {}, mlockall {}; rejected: {} states, {} paths, {} threats, {} missions; {} sync timeouts, "
      "{} stale ticks, {} fallbacks",
      s.cycles, to_string(r.loop), s.overruns, s.skipped_releases, s.work_p50_us, s.work_p99_us, s.work_max_us, s.work_mean_us, jitter,
      privilege(r.fifo_requested, s.realtime_sched), privilege(r.mlock_requested, s.memory_locked), c.rejected_states,
      c.rejected_paths, c.rejected_threats, c.rejected_missions, c.sync_timeouts, c.stale_ticks, c.fallbacks);
}

std::string stats_json(const RunReport& r) {
  const RunStats& s = r.stats;
  nlohmann::ordered_json j;
  j["cycles"] = s.cycles;
  j["overruns"] = s.overruns;
  j["skipped_releases"] = s.skipped_releases;
  j["work_us"] = {{"p50", s.work_p50_us}, {"p99", s.work_p99_us}, {"max", s.work_max_us}, {"mean", s.work_mean_us}};
  // Lockstep has no deadlines: zeros, and jitter_measured says so.
  j["jitter_us"] = {{"p50", s.jitter_p50_us}, {"p99", s.jitter_p99_us}, {"max", s.jitter_max_us}};
  j["jitter_measured"] = r.loop == LoopKind::realtime;
  j["realtime_sched"] = s.realtime_sched;
  j["memory_locked"] = s.memory_locked;
  j["rejected"] = {{"states", s.counters.rejected_states},
                   {"paths", s.counters.rejected_paths},
                   {"threats", s.counters.rejected_threats},
                   {"missions", s.counters.rejected_missions}};
  j["sync_timeouts"] = s.counters.sync_timeouts;
  j["stale_ticks"] = s.counters.stale_ticks;
  j["fallbacks"] = s.counters.fallbacks;
  j["loop"] = to_string(r.loop);
  j["speed"] = r.speed;
  j["period_s"] = r.period_s;
  j["vehicle_id"] = r.vehicle_id;
  return j.dump(2) + "\n";
}

}  // namespace hexnav::executive::adapter
