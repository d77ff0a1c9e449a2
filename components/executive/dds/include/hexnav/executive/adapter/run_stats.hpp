#pragma once

// The executive loop's timing statistics (docs/executive.md#logging-and-statistics): work time
// and jitter over the whole run (log-linear histograms) and over the last ticks (sliding
// windows, for ExecutiveStatus), overruns and skipped releases; and the run's report as text
// (the exit line) and JSON (--stats-json). RunStatistics is written by the loop thread only and
// never allocates; the reports are made after the loop stopped. No DDS here.

#include <cstdint>
#include <string>

#include "hexnav/executive/adapter/loop_kind.hpp"
#include "hexnav/executive/adapter/telemetry.hpp"
#include "hexnav/rt/histogram.hpp"

namespace hexnav::executive::adapter {

// ExecutiveStatus.cycle and window_ticks, as plain values.
struct CycleSummary {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  float last_us = 0.0F;
  float p50_us = 0.0F;  // window
  float p99_us = 0.0F;  // window
  float max_us = 0.0F;
  float jitter_p99_us = 0.0F;  // window
  float jitter_max_us = 0.0F;
  std::uint32_t window_ticks = 0;
};

// The whole run's timing (written by the loop; read after it stopped).
struct RunStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_releases = 0;
  double work_p50_us = 0, work_p99_us = 0, work_max_us = 0, work_mean_us = 0;
  double jitter_p50_us = 0, jitter_p99_us = 0, jitter_max_us = 0;
  bool realtime_sched = false;
  bool memory_locked = false;
  ServiceCounters counters;
};

class RunStatistics {
 public:
  // window_ticks: ticks in the status window (> 0).
  explicit RunStatistics(int window_ticks);

  // The tick body's wall time.
  void record_work(std::int64_t ns) noexcept;
  // Wake time - deadline (real time only).
  void record_jitter(std::int64_t ns) noexcept;
  // A tick that overran; `skipped` releases were skipped for it.
  void record_overrun(std::uint64_t skipped) noexcept;

  std::uint64_t cycles() const noexcept { return work_hist_.count(); }
  std::uint64_t overruns() const noexcept { return overruns_; }
  std::uint64_t skipped_releases() const noexcept { return skipped_; }
  // For ExecutiveStatus. Loop thread (the window's percentiles use its scratch buffer).
  CycleSummary cycle() const noexcept;
  // The whole run, with what the status does not carry filled in by the caller.
  RunStats totals(bool realtime_sched, bool memory_locked, const ServiceCounters& counters) const noexcept;

 private:
  rt::LatencyHistogram work_hist_;
  rt::LatencyHistogram jitter_hist_;
  rt::SlidingWindow work_window_;
  rt::SlidingWindow jitter_window_;
  float last_work_us_ = 0.0F;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_ = 0;
};

// What the reports say besides the numbers.
struct RunReport {
  RunStats stats;
  LoopKind loop = LoopKind::realtime;
  bool fifo_requested = false;
  bool mlock_requested = false;
  double speed = 1.0;
  double period_s = 0.1;
  std::uint32_t vehicle_id = 1;
};

// "11469 cycles (lockstep), 0 overruns, 0 releases skipped; work us p50 ..."
std::string stats_text(const RunReport& r);
// The --stats-json document (docs/executive.md), newline-terminated.
std::string stats_json(const RunReport& r);

}  // namespace hexnav::executive::adapter
