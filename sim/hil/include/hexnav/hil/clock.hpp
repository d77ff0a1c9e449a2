#pragma once

// The simulator's clocks (docs/hil-sim.md#the-lockstep-clock-default and
// #the-real-time-clock---realtime): the two DDS uses of the one flight loop (sim/flight
// loop.hpp), as its CommandSources. Plain C++, no DDS: they drive a ClockedFlight (the mission
// and the fleet mission implement it over the roles; the tests over a script), so what a tick
// publishes is the mission's, and when, and how long to wait, is the clock's. One vehicle or N.
//
//   lockstep   tick k: publish it, wait for every airborne vehicle's command of it, then for the
//              answer to every new replan request (simulated time stands still); the loop flies
//              the period. The hand-over is the application's, keyed by tick: while a command is
//              overdue the tick is sent again (resend_tick: the same samples), 0.5 ms after the
//              write (or 3 times the recent answer latency, a fleet's), then at doubling gaps up
//              to 2 ms, each resend writing its samples twice; under packet loss every tick goes
//              out with such copies at once (ResendPace); it never waits on DDS's repair timing
//              (docs/dds.md#lockstep).
//              A vehicle whose command is still missing lost_after_s after the write while
//              another vehicle's came: its executive is lost, its fail-safe flies it to a hold,
//              and it is waited for no more until its commands return (a dead executive in a
//              fleet). No vehicle's command within step_timeout_s: a step timeout, the previous
//              command flies again, three in a row end the mission.
//   real time  its own absolute deadlines, dt / speed apart (hexnav_rt's PeriodicDeadline, catch
//              up: the simulated world keeps pace with the wall): tick k is published at release
//              k, its period flown at release k + 1 with each vehicle's newest command; waits for
//              nothing. No new command for the command deadline (or the reader's DDS deadline
//              missed): that vehicle's fail-safe flies the period until commands return.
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
#include "hexnav/flight/loop.hpp"
#include "hexnav/hil/command.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/rt/percentiles.hpp"

namespace hexnav::hil {

// Percentiles of a sample (us): hexnav_rt's one rule.
using rt::Percentiles;
using rt::percentiles;

// What the clocks ask of the mission, vehicle i being the flight loop's vehicle i.
class ClockedFlight {
 public:
  virtual ~ClockedFlight() = default;
  // Takes everything that has arrived (commands, answers, requests, status).
  virtual void take() = 0;
  // Blocks until something arrives or `max` has passed.
  virtual void wait_data(std::chrono::nanoseconds max) = 0;
  // Tick k at mission time t for every airborne vehicle: the pop-ups due, the states, the clocks.
  virtual void publish_tick(long k, double t) = 0;
  // Lockstep: the tick last published, again, unchanged (an answer is overdue, or its copies
  // under loss), each sample written twice: a sample that follows a lost one of its writer was
  // seen to reach a best-effort reader only with the writer's next sample (docs/dds.md).
  virtual void resend_tick() = 0;
  // Lockstep: vehicle i's command of its tick `local` is awaited (-1: none).
  virtual void expect_tick(std::size_t i, long local) = 0;
  // Lockstep: the command of the tick awaited, once it came.
  virtual const std::optional<Command>& tick_command(std::size_t i) const = 0;
  // Real time: the newest command that came.
  virtual const std::optional<Command>& newest_command(std::size_t i) const = 0;
  // The planner's answer to vehicle i's replan request `id`, and the request itself, have come.
  virtual bool answered(std::size_t i, std::uint32_t id) const = 0;
  virtual bool request_seen(std::size_t i, std::uint32_t id) const = 0;
  // Records vehicle i's replan request `id`, first carried by the command flown from its time t.
  virtual void record_replan(std::size_t i, std::uint32_t id, double t) = 0;
  // Real time: vehicle i's reader's DDS deadline expired since the last call.
  virtual bool deadline_missed(std::size_t) { return false; }
  // Vehicle i has left the sky (a fleet's: its state instance disposed).
  virtual void landed(std::size_t) {}
  // Vehicle i flies the period from mission time t with c, or the fail-safe's hold (the tests' view).
  virtual void flying(std::size_t, double, const Command&, bool) {}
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

// As wait_for, calling again() each time `every` passes without done() (none after the
// deadline or a stop). A start-up writes its requests again this way: a reader that learns of a
// transient-local writer late was seen never to get what had been written before
// (docs/hil-sim.md#known-issues); a new write reaches it. The planner and the executive ignore a
// request of the mission they have.
inline constexpr std::chrono::seconds kStartResend{1};
template <class Done, class Again>
bool wait_for_repeating(ClockedFlight& f, const std::atomic<bool>* stop, std::chrono::steady_clock::time_point deadline, Done done,
                        Again again, std::chrono::steady_clock::duration every = kStartResend,
                        std::chrono::steady_clock::duration slice = kStopSlice) {
  for (;;) {
    const auto next = std::min(deadline, std::chrono::steady_clock::now() + every);
    if (wait_for(f, stop, next, done, slice)) return true;
    if ((stop != nullptr && stop->load()) || std::chrono::steady_clock::now() >= deadline) return false;
    again();
  }
}

// The first four are SimOptions' (hexnav-sim's --speed, --step-timeout, --plan-timeout,
// --command-deadline): their defaults are taken from it, written once (sim_params()).
struct ClockOptions {
  double speed = SimOptions{}.speed;                    // real time: simulated seconds per wall second
  double step_timeout_s = SimOptions{}.step_timeout_s;  // wall: lockstep wait per tick; real time: longest without a new command
  double plan_timeout_s = SimOptions{}.plan_timeout_s;  // wall: lockstep wait for a replan answer
  double command_deadline_s = SimOptions{}.command_deadline_s;  // real time, simulated: no new command this long engages the fail-safe
  double lost_after_s = 3.0 * SimOptions{}.command_deadline_s;  // wall: lockstep, a vehicle's command missing this long while another's came: lost
  double resend_first_s = 0.0005;  // wall: lockstep, an unanswered tick is sent again at least this long after it was
  double resend_max_s = 0.002;     // wall: ... and again at gaps doubling up to this
  // Lockstep under packet loss (ResendPace::settled): every tick is written three times once more
  // than copies_above of the recent ticks needed a resend, and once again once fewer than
  // copies_below did. 0 for copies_above: never.
  double copies_above = 0.25;
  double copies_below = 0.05;
};

// A mission's clock options: its own four, and lost_after_s three command deadlines (at most
// the step timeout). One vehicle and fleets alike.
inline ClockOptions clock_options(const SimOptions& o) {
  ClockOptions co{o.speed, o.step_timeout_s, o.plan_timeout_s, o.command_deadline_s};
  co.lost_after_s = std::min(o.step_timeout_s, 3.0 * o.command_deadline_s);
  return co;
}

// Lockstep: when an unanswered tick is first sent again: 3 times the recent latency of the
// answers that came without a resend (an exponential average), at least resend_first_s and at
// most 50 ms; then at doubling gaps up to resend_max_s or the first gap if that is longer. A
// fleet's tick (N executives on a few cores) is slower than a lone vehicle's: sending it again
// before its answers could be in would only add work.
//
// Under packet loss a resend comes too late to keep the pace: each lost packet costs the first
// gap plus the wake-ups of two processes, milliseconds on a loaded machine. So the pace also
// keeps the share of recent ticks that needed a resend (an exponential average over about 256
// ticks, from the 256th tick on): above copies_above it says every tick goes out with copies
// (copies(): ClockedFlight::resend_tick() at once after the first write, the executive answering
// them as it answers a resend, never stepping twice), below copies_below it says once again.
// Lossless runs stay under the 25 %: their resends are late answers, 2-17 % of any 256 ticks on
// the loaded 2-core machine, against 14-50 % at 10 % loss (docs/dds.md#reliability-under-packet-loss).
class ResendPace {
 public:
  static constexpr double kWindow = 256.0;  // ticks of the average (and of the warm-up)
  explicit ResendPace(const ClockOptions& o)
      : first_(o.resend_first_s), most_(o.resend_max_s), above_(o.copies_above), below_(o.copies_below) {}
  double first_s() const { return std::clamp(3.0 * avg_s_, first_, 0.05); }
  double max_s() const { return std::max(most_, first_s()); }
  // An answer came latency_s after its tick's first write, with no resend.
  void answered(double latency_s) { avg_s_ = avg_s_ == 0.0 ? latency_s : 0.9 * avg_s_ + 0.1 * latency_s; }
  // A tick ended; resent: it was sent again before its answers came. True when copies() changed.
  bool settled(bool resent) {
    share_ += ((resent ? 1.0 : 0.0) - share_) / kWindow;
    if (++ticks_ < static_cast<long>(kWindow) || above_ <= 0.0) return false;
    const bool was = copies_;
    copies_ = copies_ ? share_ >= below_ : share_ > above_;
    return copies_ != was;
  }
  bool copies() const { return copies_; }
  // The recent share of ticks that needed a resend (0..1).
  double resent_share() const { return share_; }

 private:
  double first_, most_, above_, below_;
  double avg_s_ = 0.0;
  double share_ = 0.0;
  long ticks_ = 0;
  bool copies_ = false;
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

// What a clock did (summary.json "dds" and the record's counters), summed over the vehicles.
struct ClockRun {
  long commands = 0;                  // commands flown (lockstep: with the tick's number)
  long fallbacks = 0;                 // of them flagged fallback
  long ticks = 0;                     // ticks published
  Percentiles latency_us;             // lockstep: tick written -> its commands taken
  long step_timeouts = 0;             // lockstep: ticks whose commands did not come; vehicles lost
  long resends = 0;                   // lockstep: ticks sent again while their answer was overdue
  long copied = 0;                    // lockstep: ticks written with copies at once (packet loss seen: ResendPace)
  long plan_waits = 0;
  double plan_wait_ms = 0.0;
  Percentiles jitter_us;              // real time: |wake-up - deadline|
  Percentiles work_us;                // real time: wake-up -> end of the tick's work
  long overruns = 0;                  // real time: work ended past the next deadline
  std::uint32_t replans = 0;          // the highest replan_request_id flown
  // The command-loss fail-safe (docs/hil-sim.md#command-loss-fail-safe).
  long failsafe_events = 0;           // times it engaged
  long failsafe_ticks = 0;            // periods flown by it
  std::vector<double> failsafe_engage_ms;  // per event: wall ms from the last new command to engaging
  std::vector<double> failsafe_brake_s;    // per event reaching it: simulated s from braking to the hold speed
  executive::Mode end_mode = executive::Mode::idle;  // vehicle 0's last command's
  bool interrupted = false;           // `stop` was set
  std::string early_end;              // why the clock ended the flight itself ("" if it did not)
};

// Flies the loop (launched: FlightLoop::launch) to its end over f. The loop's early_end() and
// every vehicle's counters are set; run.early_end says the same ("" when interrupted).
ClockRun run_lockstep(flight::FlightLoop& loop, ClockedFlight& flight, const ClockOptions& options, const Log& log,
                      const std::atomic<bool>* stop);
ClockRun run_realtime(flight::FlightLoop& loop, ClockedFlight& flight, const ClockOptions& options, const std::atomic<bool>* stop);

}  // namespace hexnav::hil
