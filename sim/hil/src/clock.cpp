#include "hexnav/hil/clock.hpp"

#include <sys/prctl.h>

#include <algorithm>
#include <cstdlib>
#include <map>

#include "hexnav/rt/periodic.hpp"
#include "hexnav/rt/realtime.hpp"

namespace hexnav::hil {

namespace {

using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) { return std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); }
Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }
bool is_set(const std::atomic<bool>* stop) { return stop != nullptr && stop->load(); }

void take_command(ClockRun& run, ClockedFlight& f, const Command& c) {
  ++run.commands;
  run.fallbacks += c.fallback ? 1 : 0;
  f.command_taken(c);
}

}  // namespace

ClockRun run_lockstep(ClockedFlight& f, const ClockOptions& o, const Log& log, const std::atomic<bool>* stop) {
  ClockRun run;
  const double dt = o.dt_s;
  std::vector<double> latency;
  latency.reserve(static_cast<std::size_t>(std::min<long>(o.steps, 2'000'000)));
  Command cmd;  // before the first command: at rest, idle
  int in_a_row = 0;
  ResendPace pace(o);
  for (long k = 0; k < o.steps; ++k) {
    if (is_set(stop)) {
      run.interrupted = true;
      break;
    }
    const double t = static_cast<double>(k) * dt;
    f.expect_tick(k);
    // Stamped before the write: the executive may take the tick (and the test's player start a
    // hold) before this thread is scheduled again after dds_write returns.
    const auto t0 = Clock::now();
    f.publish_tick(k, t);
    const auto has_command = [&] { return f.tick_command().has_value(); };
    const bool got = wait_resending([&](Clock::time_point until) { return wait_for(f, stop, until, has_command); }, stop, pace, t0,
                                    t0 + seconds(o.step_timeout_s), run.resends, [&] { f.resend_tick(); });
    if (got) {
      latency.push_back(us_since(t0));
      in_a_row = 0;
      cmd = *f.tick_command();
      take_command(run, f, cmd);
    } else if (is_set(stop)) {
      run.interrupted = true;
      break;
    } else {
      ++run.step_timeouts;
      if (log) {
        log("tick " + std::to_string(k) + " (t " + std::to_string(t) + " s): no command within " + std::to_string(o.step_timeout_s) +
            " s; flying the previous one (" + std::to_string(in_a_row + 1) + " in a row)");
      }
      if (++in_a_row >= 3) {
        run.early_end = "executive not responding";
        break;
      }
    }
    f.expect_tick(-1);

    // A new replan request: simulated time stands still until the planner's answer is in.
    if (got && cmd.replan_request_id > run.replans) {
      for (std::uint32_t id = run.replans + 1; id <= cmd.replan_request_id; ++id) {
        ++run.plan_waits;
        const auto w0 = Clock::now();
        const bool answered = wait_for(f, stop, w0 + seconds(o.plan_timeout_s), [&] { return f.answered(id); });
        // The request itself comes on another writer: give it a moment when the answer overtook it.
        if (answered) wait_for(f, stop, Clock::now() + std::chrono::seconds(2), [&] { return f.request_seen(id); });
        run.plan_wait_ms += us_since(w0) / 1000.0;
        if (!answered) {
          if (is_set(stop)) {
            run.interrupted = true;
          } else {
            run.early_end = "planner not responding (no answer to replan request " + std::to_string(id) + " within " +
                            std::to_string(static_cast<long>(o.plan_timeout_s)) + " s)";
          }
          break;
        }
        f.record_replan(id, t);
      }
      run.replans = cmd.replan_request_id;
      if (run.interrupted || !run.early_end.empty()) break;
    }

    run.end_mode = cmd.mode;
    // No fail-safe in lockstep: simulated time does not pass without the executive's command
    // (a missed tick flies the previous one, the third in a row ends the mission), so no command
    // is ever flown for longer than the deadline's 3 periods (docs/hil-sim.md).
    if (f.fly(t, cmd, false)) break;
  }
  run.latency_us = percentiles(std::move(latency));
  return run;
}

ClockRun run_realtime(ClockedFlight& f, const ClockOptions& o, const std::atomic<bool>* stop) {
  ClockRun run;
  const double dt = o.dt_s;
  const auto period_ns = static_cast<std::int64_t>(std::llround(dt / o.speed * 1e9));
  // The default timer slack (50 us) would be most of the wake-up jitter.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  std::vector<double> jitter, work;
  jitter.reserve(static_cast<std::size_t>(std::min<long>(o.steps, 2'000'000)));
  work.reserve(jitter.capacity());
  Command cmd;
  std::uint64_t flown_seq = 0;
  std::uint32_t recorded = 0;                      // replan requests recorded (in id order)
  std::map<std::uint32_t, double> requested_at;    // by id: the mission time of the command that carried it first
  // The simulated world keeps pace with the wall: periods missed by a slow tick are flown at once.
  rt::PeriodicDeadline pacer(period_ns, rt::OverrunPolicy::catch_up);
  pacer.start(rt::monotonic_ns());  // release 0 at once
  auto last_new_command = Clock::now();
  const Clock::duration deadline = seconds(o.command_deadline_s / o.speed);
  bool failsafe = false;
  const std::int64_t slice_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(kStopSlice).count();
  for (long k = 0;; ++k) {
    // Toward the release in slices, so a stop is seen within kStopSlice at any --speed (a period
    // is 100 s at 0.001x); the last stretch is the pacer's own absolute sleep.
    while (!is_set(stop) && pacer.next_deadline_ns() - rt::monotonic_ns() > slice_ns) rt::sleep_until_ns(rt::monotonic_ns() + slice_ns);
    const rt::Release r = pacer.wait();
    if (k > 0) jitter.push_back(static_cast<double>(std::llabs(r.jitter_ns())) / 1000.0);
    if (is_set(stop)) {
      run.interrupted = true;
      break;
    }
    f.take();
    const bool missed = f.deadline_missed();  // read every release: a miss counts for this one only
    if (k > 0) {
      // The period [t_prev, t_prev + dt] is flown with the newest command.
      const double t_prev = static_cast<double>(k - 1) * dt;
      if (const auto& newest = f.newest_command(); newest && newest->seq != flown_seq) {
        cmd = *newest;
        flown_seq = cmd.seq;
        take_command(run, f, cmd);
        last_new_command = Clock::now();
        for (std::uint32_t id = run.replans + 1; id <= cmd.replan_request_id; ++id) requested_at[id] = t_prev;
        run.replans = std::max(run.replans, cmd.replan_request_id);
        failsafe = false;  // commands are back: the executive flies again
      } else if (Clock::now() - last_new_command > seconds(o.step_timeout_s)) {
        run.early_end = "executive not responding";
        break;
      } else if (!failsafe && flown_seq != 0 && (missed || Clock::now() - last_new_command > deadline)) {
        // The command is lost (PX4's offboard loss): brake to a hold until commands return.
        failsafe = true;
        ++run.failsafe_events;
        run.failsafe_engage_ms.push_back(us_since(last_new_command) / 1000.0);
      }
      run.failsafe_ticks += failsafe ? 1 : 0;
      // Replan answers come when they come; they are recorded in request order.
      while (recorded < run.replans && f.answered(recorded + 1)) {
        ++recorded;
        f.record_replan(recorded, requested_at[recorded]);
      }
      run.end_mode = cmd.mode;
      if (f.fly(t_prev, cmd, failsafe)) break;
      if (k >= o.steps) break;  // the time limit: periods 0 .. steps - 1 flown
    }
    f.publish_tick(k, static_cast<double>(k) * dt);
    const std::int64_t done = rt::monotonic_ns();
    work.push_back(static_cast<double>(done - r.wake_ns) / 1000.0);
    pacer.finish(done);  // an overrun: the work ended past the next release
  }
  run.overruns = static_cast<long>(pacer.overruns());
  while (recorded < run.replans) {
    ++recorded;
    f.record_replan(recorded, requested_at[recorded]);
  }
  run.jitter_us = percentiles(std::move(jitter));
  run.work_us = percentiles(std::move(work));
  return run;
}

}  // namespace hexnav::hil
