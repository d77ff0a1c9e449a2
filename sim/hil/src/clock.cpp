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
using flight::LoopVehicle;

double us_since(Clock::time_point t0) { return std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); }
Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }
bool is_set(const std::atomic<bool>* stop) { return stop != nullptr && stop->load(); }
std::string percent(double share) { return std::to_string(static_cast<int>(share * 100.0 + 0.5)) + " %"; }

// What both clocks share: the loop's vehicles, the mission's side, the counts.
class ClockSource : public flight::CommandSource {
 public:
  ClockSource(flight::FlightLoop& loop, ClockedFlight& f, const ClockOptions& o, const std::atomic<bool>* stop)
      : loop_(loop), f_(f), o_(o), stop_(stop), per_(loop.vehicles().size()) {}
  bool stopped() const override { return is_set(stop_); }
  void landed(LoopVehicle& v) override { f_.landed(v.index); }
  void flying(const LoopVehicle& v, double t) override {
    run_.failsafe_ticks += v.failsafe ? 1 : 0;
    f_.flying(v.index, t, v.cmd, v.failsafe);
  }
  ClockRun finish() {
    for (const auto& v : loop_.vehicles()) {
      run_.commands += v->commands;
      run_.fallbacks += v->fallbacks;
      run_.replans = std::max(run_.replans, v->replans);
    }
    if (!loop_.vehicles().empty()) run_.end_mode = loop_.vehicles().front()->end_mode;
    run_.interrupted = loop_.interrupted();
    run_.early_end = loop_.interrupted() ? "" : loop_.early_end();
    run_.failsafe_brake_s = loop_.brake_s();
    return std::move(run_);
  }

 protected:
  // Per vehicle, beside the loop's: what only the clock keeps.
  struct Per {
    int in_a_row = 0;                             // lockstep: ticks missed in a row
    bool lost = false;                            // lockstep: not waited for (its executive is lost)
    std::uint64_t flown_seq = 0;                  // real time: the newest command flown
    Clock::time_point last_new_command = Clock::now();
    std::uint32_t recorded = 0;                   // real time: replan events recorded (in id order)
    std::map<std::uint32_t, double> requested_at; // real time: by id, the time of the command that carried it first
  };
  std::string who(const LoopVehicle& v) const {
    return loop_.vehicles().size() > 1 ? "the executive of vehicle " + std::to_string(v.id) + " is" : "executive";
  }
  // The fail-safe engages for v (its command is lost); counted once per event.
  void engage(LoopVehicle& v) {
    if (v.failsafe) return;
    v.failsafe = true;
    ++run_.failsafe_events;
    run_.failsafe_engage_ms.push_back(us_since(per_[v.index].last_new_command) / 1000.0);
  }
  void took(LoopVehicle& v, const Command& c) {
    v.take(c);
    per_[v.index].last_new_command = Clock::now();
  }

  flight::FlightLoop& loop_;
  ClockedFlight& f_;
  const ClockOptions& o_;
  const std::atomic<bool>* stop_;
  std::vector<Per> per_;
  ClockRun run_;
};

class LockstepSource final : public ClockSource {
 public:
  LockstepSource(flight::FlightLoop& loop, ClockedFlight& f, const ClockOptions& o, const Log& log, const std::atomic<bool>* stop)
      : ClockSource(loop, f, o, stop), log_(log), pace_(o) {
    latency_.reserve(100'000);
  }

  void publish(long k, double t) override {
    for (auto& v : loop_.vehicles()) {
      if (v->airborne) f_.expect_tick(v->index, v->local(k));
    }
    // Stamped before the write: an executive may take the tick (and the test's player start a
    // hold) before this thread is scheduled again after dds_write returns.
    t0_ = Clock::now();
    f_.publish_tick(k, t);
    ++run_.ticks;
    if (pace_.copies()) {
      f_.resend_tick();  // packet loss seen: the tick's copies at once (ResendPace)
      ++run_.copied;
    }
  }

  bool commands(long k, double) override {
    const auto waited = [&](const LoopVehicle& v) { return v.airborne && !per_[v.index].lost; };
    const auto has = [&](const LoopVehicle& v) { return f_.tick_command(v.index).has_value(); };
    const auto all_in = [&] {
      return std::all_of(loop_.vehicles().begin(), loop_.vehicles().end(), [&](const auto& v) { return !waited(*v) || has(*v); });
    };
    const auto any_in = [&] {
      return std::any_of(loop_.vehicles().begin(), loop_.vehicles().end(), [&](const auto& v) { return v->airborne && has(*v); });
    };
    // Every awaited command in; or, once another vehicle's is, lost_after_s for the missing.
    const auto lag = t0_ + seconds(o_.lost_after_s);
    const auto done = [&] { return all_in() || (any_in() && Clock::now() >= lag); };
    const long resends_before = run_.resends;
    const bool got_all = wait_resending([&](Clock::time_point until) { return wait_for(f_, stop_, until, done, std::chrono::milliseconds(5)); },
                                        stop_, pace_, t0_, t0_ + seconds(o_.step_timeout_s), run_.resends, [&] { f_.resend_tick(); });
    if (pace_.settled(run_.resends > resends_before) && log_) {
      log_(pace_.copies() ? "packet loss: " + percent(pace_.resent_share()) + " of the recent ticks were sent again; each tick now goes out with copies"
                          : "packet loss gone: " + percent(pace_.resent_share()) + " of the recent ticks were sent again; each tick goes out once again");
    }
    if (!got_all && stopped()) return false;
    const bool some = any_in();
    if (got_all && all_in()) latency_.push_back(us_since(t0_));
    bool silent = !some;
    for (auto& vp : loop_.vehicles()) {
      LoopVehicle& v = *vp;
      if (!v.airborne) continue;
      Per& p = per_[v.index];
      if (const auto& c = f_.tick_command(v.index)) {
        if (p.lost && log_) log_(who(v) + " answering again (tick " + std::to_string(v.local(k)) + "): it flies again");
        took(v, *c);
        p.in_a_row = 0;
        p.lost = false;
      } else if (some) {
        // Another vehicle answered: this one's executive is lost. Its fail-safe holds it, the
        // others fly on, and it is not waited for until it answers again.
        if (!p.lost) {
          ++run_.step_timeouts;
          if (log_) {
            log_(who(v) + " not answering: no command for tick " + std::to_string(v.local(k)) + " within " + std::to_string(o_.lost_after_s) +
                 " s while the others came; its fail-safe holds it");
          }
          p.lost = true;
        }
        engage(v);
      } else if (p.lost) {
        engage(v);  // still lost: still holding
      } else {
        ++run_.step_timeouts;
        if (log_) {
          log_((loop_.vehicles().size() > 1 ? "vehicle " + std::to_string(v.id) + ", " : std::string()) + "tick " +
               std::to_string(v.local(k)) + " (t " + std::to_string(v.tau(k)) + " s): no command within " + std::to_string(o_.step_timeout_s) +
               " s; flying the previous one (" + std::to_string(p.in_a_row + 1) + " in a row)");
        }
        ++p.in_a_row;
      }
    }
    if (silent) {
      // No airborne vehicle answered: three such ticks in a row end the mission.
      if (++silent_in_a_row_ >= 3) {
        const LoopVehicle* first = nullptr;
        for (auto& v : loop_.vehicles()) {
          if (first == nullptr && v->airborne) first = v.get();
        }
        loop_.end((first != nullptr ? who(*first) : std::string("executive")) + " not responding");
        return false;
      }
    } else {
      silent_in_a_row_ = 0;
    }
    for (auto& v : loop_.vehicles()) {
      if (v->airborne) f_.expect_tick(v->index, -1);
    }
    // A new replan request: simulated time stands still until the planner's answer is in.
    for (auto& vp : loop_.vehicles()) {
      LoopVehicle& v = *vp;
      if (!v.airborne || v.failsafe || v.cmd.replan_request_id <= v.replans) continue;
      for (std::uint32_t id = v.replans + 1; id <= v.cmd.replan_request_id; ++id) {
        ++run_.plan_waits;
        const auto w0 = Clock::now();
        const bool answered = wait_for(f_, stop_, w0 + seconds(o_.plan_timeout_s), [&] { return f_.answered(v.index, id); });
        // The request itself comes on another writer: give it a moment when the answer overtook it.
        if (answered) wait_for(f_, stop_, Clock::now() + std::chrono::seconds(2), [&] { return f_.request_seen(v.index, id); });
        run_.plan_wait_ms += us_since(w0) / 1000.0;
        if (!answered) {
          if (!stopped()) {
            loop_.end("planner not responding (no answer to " +
                      (loop_.vehicles().size() > 1 ? "vehicle " + std::to_string(v.id) + "'s " : std::string()) + "replan request " +
                      std::to_string(id) + " within " + std::to_string(static_cast<long>(o_.plan_timeout_s)) + " s)");
          }
          return false;
        }
        f_.record_replan(v.index, id, v.tau(k));
      }
      v.replans = v.cmd.replan_request_id;
    }
    return true;
  }

  ClockRun done() {
    run_.latency_us = percentiles(std::move(latency_));
    return finish();
  }

 private:
  const Log& log_;
  ResendPace pace_;
  Clock::time_point t0_{};
  std::vector<double> latency_;
  int silent_in_a_row_ = 0;
};

class RealtimeSource final : public ClockSource {
 public:
  RealtimeSource(flight::FlightLoop& loop, ClockedFlight& f, const ClockOptions& o, const std::atomic<bool>* stop)
      : ClockSource(loop, f, o, stop),
        pacer_(static_cast<std::int64_t>(std::llround(loop.dt() / o.speed * 1e9)), rt::OverrunPolicy::catch_up),
        deadline_(seconds(o.command_deadline_s / o.speed)) {
    // The default timer slack (50 us) would be most of the wake-up jitter.
    prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
    jitter_.reserve(100'000);
    work_.reserve(100'000);
    pacer_.start(rt::monotonic_ns());  // release 0 at once
  }

  void publish(long k, double t) override {
    if (k == 0) wake_ns_ = release(false);
    f_.publish_tick(k, t);
    ++run_.ticks;
    const std::int64_t done = rt::monotonic_ns();
    work_.push_back(static_cast<double>(done - wake_ns_) / 1000.0);
    pacer_.finish(done);  // an overrun: the work ended past the next release
  }

  // At release k + 1 the period [t, t + dt] of tick k is flown with each vehicle's newest command.
  bool commands(long k, double) override {
    wake_ns_ = release(true);
    if (stopped()) return false;
    f_.take();
    for (auto& vp : loop_.vehicles()) {
      LoopVehicle& v = *vp;
      if (!v.airborne) continue;
      Per& p = per_[v.index];
      const bool missed = f_.deadline_missed(v.index);  // read every release: a miss counts for this one only
      const double tau = v.tau(k);
      if (const auto& newest = f_.newest_command(v.index); newest && newest->seq != p.flown_seq) {
        took(v, *newest);  // commands are back: the executive flies again
        p.flown_seq = newest->seq;
        for (std::uint32_t id = v.replans + 1; id <= v.cmd.replan_request_id; ++id) p.requested_at[id] = tau;
        v.replans = std::max(v.replans, v.cmd.replan_request_id);
      } else if (Clock::now() - p.last_new_command > seconds(o_.step_timeout_s)) {
        loop_.end(who(v) + " not responding");
        return false;
      } else if (p.flown_seq != 0 && (missed || Clock::now() - p.last_new_command > deadline_)) {
        engage(v);  // the command is lost (PX4's offboard loss): brake to a hold until commands return
      }
      // Replan answers come when they come; they are recorded in request order.
      while (p.recorded < v.replans && f_.answered(v.index, p.recorded + 1)) {
        ++p.recorded;
        f_.record_replan(v.index, p.recorded, p.requested_at[p.recorded]);
      }
    }
    return true;
  }

  ClockRun done() {
    run_.overruns = static_cast<long>(pacer_.overruns());
    for (auto& v : loop_.vehicles()) {
      Per& p = per_[v->index];
      while (p.recorded < v->replans) {
        ++p.recorded;
        f_.record_replan(v->index, p.recorded, p.requested_at[p.recorded]);
      }
    }
    run_.jitter_us = percentiles(std::move(jitter_));
    run_.work_us = percentiles(std::move(work_));
    return finish();
  }

 private:
  // Toward the next release in slices, so a stop is seen within kStopSlice at any --speed (a
  // period is 100 s at 0.001x); the last stretch is the pacer's own absolute sleep.
  std::int64_t release(bool jitter) {
    const std::int64_t slice_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(kStopSlice).count();
    while (!stopped() && pacer_.next_deadline_ns() - rt::monotonic_ns() > slice_ns) rt::sleep_until_ns(rt::monotonic_ns() + slice_ns);
    const rt::Release r = pacer_.wait();
    if (jitter) jitter_.push_back(static_cast<double>(std::llabs(r.jitter_ns())) / 1000.0);
    return r.wake_ns;
  }

  rt::PeriodicDeadline pacer_;
  Clock::duration deadline_;
  std::int64_t wake_ns_ = 0;
  std::vector<double> jitter_, work_;
};

}  // namespace

ClockRun run_lockstep(flight::FlightLoop& loop, ClockedFlight& f, const ClockOptions& o, const Log& log, const std::atomic<bool>* stop) {
  LockstepSource source(loop, f, o, log, stop);
  loop.run(source);
  return source.done();
}

ClockRun run_realtime(flight::FlightLoop& loop, ClockedFlight& f, const ClockOptions& o, const std::atomic<bool>* stop) {
  RealtimeSource source(loop, f, o, stop);
  loop.run(source);
  return source.done();
}

}  // namespace hexnav::hil
