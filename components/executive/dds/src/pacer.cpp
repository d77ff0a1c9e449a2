#include "hexnav/executive/adapter/pacer.hpp"

#include <algorithm>
#include <cmath>


namespace hexnav::executive::adapter {

// ---- real time ----------------------------------------------------------------------------------

std::int64_t RealtimePacer::release_period_ns(std::int64_t control_period_ns, double speed) noexcept {
  return std::max<std::int64_t>(1, std::llround(static_cast<double>(control_period_ns) / speed));
}

void RealtimePacer::start(std::int64_t now_ns, std::int64_t control_period_ns) noexcept {
  start_ns_ = now_ns;
  deadline_ = rt::PeriodicDeadline(release_period_ns(control_period_ns, speed_), rt::OverrunPolicy::skip);
  deadline_.start(now_ns);
  k_ = 0;
}

RealtimePacer::Tick RealtimePacer::wait() noexcept {
  const rt::Release r = deadline_.wait();
  Tick t;
  t.k = k_++;
  t.deadline_ns = r.deadline_ns;
  t.wake_ns = r.wake_ns;
  t.now_s = speed_ * static_cast<double>(t.wake_ns - start_ns_) * 1e-9;
  return t;
}

RealtimePacer::Finish RealtimePacer::finish(std::int64_t end_ns, std::int64_t control_period_ns) noexcept {
  // A mission with another control period: from the next release, one new period after this
  // tick's deadline.
  const std::int64_t period = release_period_ns(control_period_ns, speed_);
  if (period != deadline_.period_ns()) deadline_.set_period(period);
  const std::uint64_t skipped_before = deadline_.skipped();
  Finish f;
  f.overrun = deadline_.finish(end_ns);
  f.skipped = deadline_.skipped() - skipped_before;
  return f;
}

// ---- lockstep -----------------------------------------------------------------------------------

bool synced(const ClockTick& c, const SeenInputs& seen) noexcept {
  if (c.state_seq != 0 && seen.state_seq < c.state_seq) return false;
  // A fleet's other vehicles: their states of this tick are in the clock itself (c.sky).
  if (seen.threat_generation < c.threat_generation) return false;
  if (c.plan_id != 0 && !(seen.has_mission && seen.mission_id == c.mission_id && seen.plan_id >= c.plan_id)) return false;
  return true;
}

void describe_missing(const ClockTick& c, const SeenInputs& seen, FixedText<160>& out) noexcept {
  if (c.state_seq != 0 && seen.state_seq < c.state_seq) {
    out.add("vehicle state seq ").add_uint(c.state_seq).add(" (seen ").add_uint(seen.state_seq).add(") ");
  }
  if (seen.threat_generation < c.threat_generation) {
    out.add("threat generation ").add_uint(c.threat_generation).add(" (seen ").add_uint(seen.threat_generation).add(") ");
  }
  if (c.plan_id != 0 && !(seen.has_mission && seen.mission_id == c.mission_id && seen.plan_id >= c.plan_id)) {
    out.add("mission ").add_uint(c.mission_id).add(" plan ").add_uint(c.plan_id);
  }
}

LockstepPacer::Decision LockstepPacer::on_clock(const ClockTick& c, std::int64_t control_period_ns) noexcept {
  Decision d;
  if (c.state == ClockTick::State::finished && c.mission_id != finished_mission_) {
    finished_mission_ = c.mission_id;
    d.finished = true;
  }
  if (c.state != ClockTick::State::running) return d;
  if (have_clock_ && c.mission_id == clock_mission_ && c.tick == clock_tick_) {
    d.repeat = true;  // stepped already: answered again, never stepped twice
    return d;
  }
  if (have_clock_ && c.mission_id == clock_mission_ && c.tick < clock_tick_) return d;  // an old tick sent again late: nothing
  if (c.period_ns != control_period_ns && c.mission_id != period_warned_mission_) {
    // The executive steps on its mission's control period whatever the clock says; a
    // simulator on another period flies a different vehicle than the executive predicts.
    period_warned_mission_ = c.mission_id;
    d.period_mismatch = true;
  }
  d.step = true;
  return d;
}

void LockstepPacer::stepped(const ClockTick& c) noexcept {
  have_clock_ = true;
  clock_mission_ = c.mission_id;
  clock_tick_ = c.tick;
}

LockstepPacer::Sync LockstepPacer::sync(const ClockTick& c, SyncSource& src, std::int64_t timeout_ns) noexcept {
  if (synced(c, src.seen())) return Sync::synced;
  const std::int64_t deadline = src.now_ns() + timeout_ns;
  for (;;) {
    src.poll();
    if (synced(c, src.seen())) return Sync::synced;
    const std::int64_t left = deadline - src.now_ns();
    if (left <= 0) return Sync::timed_out;
    if (!src.wait(std::min(left, kSyncSlice_ns))) return Sync::stopped;
  }
}

}  // namespace hexnav::executive::adapter
