#pragma once

// The simulator's clock loops (docs/hil-sim.md#the-lockstep-clock-default and
// #the-real-time-clock---realtime). Plain C++, no DDS: the loops drive a ClockedFlight (the
// mission implements it over the roles and the recorder; the tests over a script), so what a
// tick does is the mission's and when, and how long to wait, is the clock's.
//
//   lockstep   tick k: publish it, wait for its command (step timeout: fly the previous one
//              again, three in a row end the mission), wait for the answer to every new replan
//              request (simulated time stands still), then fly the period. The hand-over is the
//              application's, keyed by tick: while the command is overdue the tick is sent again
//              (resend_tick: the same samples), 0.5 ms after the write (or 3 times the recent
//              answer latency, a fleet's), then at doubling gaps up to 2 ms; it never waits on
//              DDS's repair timing (docs/dds.md#lockstep).
//   real time  its own absolute deadlines, dt / speed apart (hexnav_rt's PeriodicDeadline, catch
//              up: the simulated world keeps pace with the wall): at release k >= 1 fly the
//              period k - 1 with the newest command, then publish tick k; waits for nothing.
//              No new command for the command deadline: the vehicle's fail-safe flies the
//              period (brakes to a hold) until commands return.
//
// Both run on the caller's thread (the mission's one thread) until the flight ends.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/executive/executive.hpp"
#include "hexnav/hil/command.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/rt/percentiles.hpp"

namespace hexnav::hil {

// Percentiles of a sample (us): hexnav_rt's one rule.
using rt::Percentiles;
using rt::percentiles;

// What the clock loops ask of the mission.
class ClockedFlight {
 public:
  virtual ~ClockedFlight() = default;
  // Takes everything that has arrived (commands, answers, requests, status).
  virtual void take() = 0;
  // Blocks until something arrives or `max` has passed.
  virtual void wait_data(std::chrono::nanoseconds max) = 0;
  // Lockstep: the command of tick k is awaited (-1: none).
  virtual void expect_tick(long k) = 0;
  // Lockstep: the command of the tick awaited, once it came.
  virtual const std::optional<Command>& tick_command() const = 0;
  // Real time: the newest command that came.
  virtual const std::optional<Command>& newest_command() const = 0;
  // Tick k at mission time t: the pop-ups due, the vehicle's state, the SimClock.
  virtual void publish_tick(long k, double t) = 0;
  // Lockstep: the tick last published, again, unchanged (its answer is overdue).
  virtual void resend_tick() = 0;
  // The planner's answer to replan request `id`, and the request itself, have come.
  virtual bool answered(std::uint32_t id) const = 0;
  virtual bool request_seen(std::uint32_t id) const = 0;
  // Records replan request `id`, first carried by the command flown from mission time t.
  virtual void record_replan(std::uint32_t id, double t) = 0;
  // A new command is flown from now on (its cycle time goes into the record).
  virtual void command_taken(const Command& c) = 0;
  // Flies the period [t, t + dt] with c; true when the flight is over (arrived, aborted, a
  // terminal hold): the vehicle does not move when the command's mode already decided it.
  // failsafe: the command is lost (real time, past the deadline): the vehicle brakes to a hold.
  virtual bool fly(double t, const Command& c, bool failsafe) = 0;
  // Real time: the vehicle reader's DDS deadline expired since the last call.
  virtual bool deadline_missed() { return false; }
};

// Takes until done() holds, the deadline passes or `stop` is set, waiting for data at most
// kStopSlice at a time (so a stop is seen within it); true when done() held.
inline constexpr std::chrono::milliseconds kStopSlice{50};
// slice: at most this long between two looks (done() on a matched count, which wakes nothing).
template <class Done>
bool wait_for(ClockedFlight& f, const std::atomic<bool>* stop, std::chrono::steady_clock::time_point deadline, Done done,
              std::chrono::steady_clock::duration slice = kStopSlice) {
  for (;;) {
    f.take();
    if (done()) return true;
    if (stop != nullptr && stop->load()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    f.wait_data(std::chrono::duration_cast<std::chrono::nanoseconds>(std::min<std::chrono::steady_clock::duration>(deadline - now, slice)));
  }
}

struct ClockOptions {
  double dt_s = 0.1;             // the control period (simulated)
  long steps = 0;                // the time limit in ticks
  double speed = 1.0;            // real time: simulated seconds per wall second
  double step_timeout_s = 5.0;   // wall: lockstep wait per tick; real time: longest without a new command
  double plan_timeout_s = 120.0; // wall: lockstep wait for a replan answer
  double command_deadline_s = 0.3; // real time, simulated: no new command this long engages the fail-safe
  double resend_first_s = 0.0005;  // wall: lockstep, an unanswered tick is sent again at least this long after it was
  double resend_max_s = 0.002;     // wall: ... and again at gaps doubling up to this
};

// Lockstep: when an unanswered tick is first sent again: 3 times the recent latency of the
// answers that came without a resend (an exponential average), at least resend_first_s and at
// most 50 ms; then at doubling gaps up to resend_max_s or the first gap if that is longer. A
// fleet's tick (N executives on a few cores) is slower than a lone vehicle's: sending it again
// before its answers could be in would only add work.
class ResendPace {
 public:
  explicit ResendPace(const ClockOptions& o) : first_(o.resend_first_s), most_(o.resend_max_s) {}
  double first_s() const { return std::clamp(3.0 * avg_s_, first_, 0.05); }
  double max_s() const { return std::max(most_, first_s()); }
  // An answer came latency_s after its tick's first write, with no resend.
  void answered(double latency_s) { avg_s_ = avg_s_ == 0.0 ? latency_s : 0.9 * avg_s_ + 0.1 * latency_s; }

 private:
  double first_, most_;
  double avg_s_ = 0.0;
};

// Lockstep's hand-over: wait_until(tp) waits for the answer until tp (true: it came); while it
// has not, the tick is sent again (resend()), pace.first_s() after t0 (its first write), then at
// doubling gaps up to pace.max_s(), until `deadline`. True when the answer came. Counts resends.
template <class WaitUntil, class Resend>
bool wait_resending(WaitUntil wait_until, const std::atomic<bool>* stop, ResendPace& pace, std::chrono::steady_clock::time_point t0,
                    std::chrono::steady_clock::time_point deadline, long& resends, Resend resend) {
  using std::chrono::duration_cast;
  using Dur = std::chrono::steady_clock::duration;
  Dur gap = duration_cast<Dur>(std::chrono::duration<double>(pace.first_s()));
  const Dur most = duration_cast<Dur>(std::chrono::duration<double>(pace.max_s()));
  auto next = t0 + gap;
  bool again = false;
  for (;;) {
    if (wait_until(std::min(next, deadline))) {
      if (!again) pace.answered(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      return true;
    }
    if ((stop != nullptr && stop->load()) || std::chrono::steady_clock::now() >= deadline) return false;
    resend();
    ++resends;
    again = true;
    gap = std::min(gap * 2, most);
    next = std::chrono::steady_clock::now() + gap;
  }
}

// What a clock loop did (summary.json "dds" and the record's counters).
struct ClockRun {
  long commands = 0;                  // commands flown (lockstep: with the tick's number)
  long fallbacks = 0;                 // of them flagged fallback
  Percentiles latency_us;             // lockstep: tick written -> its command taken
  long step_timeouts = 0;
  long resends = 0;                   // lockstep: ticks sent again while their answer was overdue
  long plan_waits = 0;
  double plan_wait_ms = 0.0;
  Percentiles jitter_us;              // real time: |wake-up - deadline|
  Percentiles work_us;                // real time: wake-up -> end of the tick's work
  long overruns = 0;                  // real time: work ended past the next deadline
  std::uint32_t replans = 0;          // the highest replan_request_id flown
  // Real time: the command-loss fail-safe (docs/hil-sim.md#command-loss-fail-safe).
  long failsafe_events = 0;           // times it engaged
  long failsafe_ticks = 0;            // periods flown by it
  std::vector<double> failsafe_engage_ms;  // per event: wall ms from the last new command to engaging
  executive::Mode end_mode = executive::Mode::idle;
  bool interrupted = false;           // `stop` was set
  std::string early_end;              // why the loop ended the flight itself ("" if it did not)
};

ClockRun run_lockstep(ClockedFlight& flight, const ClockOptions& options, const Log& log, const std::atomic<bool>* stop);
ClockRun run_realtime(ClockedFlight& flight, const ClockOptions& options, const std::atomic<bool>* stop);

}  // namespace hexnav::hil
