// When the loop ticks (pacer.hpp): deadline arithmetic, the overrun policy, the SimClock rules
// and the lockstep sync wait, with fake clocks where time matters. No domain.
#include <catch2/catch.hpp>

#include <string>

#include "hexnav/executive/adapter/pacer.hpp"
#include "hexnav/rt/realtime.hpp"

using namespace hexnav::executive::adapter;

namespace {
constexpr std::int64_t kMs = 1'000'000;
}  // namespace

TEST_CASE("real-time pacer: a release every period / speed, overruns skip the missed releases", "[executive][pacer]") {
  CHECK(RealtimePacer::release_period_ns(100 * kMs, 1.0) == 100 * kMs);
  CHECK(RealtimePacer::release_period_ns(100 * kMs, 4.0) == 25 * kMs);
  CHECK(RealtimePacer::release_period_ns(1, 1000.0) == 1);  // never 0
  RealtimePacer p(2.0);
  // Started 10 s ago: every release below is already due, so wait() returns at once.
  const std::int64_t s = hexnav::rt::monotonic_ns() - 10'000 * kMs;
  p.start(s, 100 * kMs);
  CHECK(p.period_ns() == 50 * kMs);
  RealtimePacer::Tick t = p.wait();
  CHECK(t.k == 0);
  CHECK(t.deadline_ns == s);
  CHECK(t.jitter_ns() >= 10'000 * kMs);
  CHECK(t.now_s >= 2.0 * 10.0);  // speed * (wake - start)
  // Work within the period: the next release is one period after this one's deadline.
  RealtimePacer::Finish f = p.finish(s + 30 * kMs, 100 * kMs);
  CHECK_FALSE(f.overrun);
  CHECK(p.next_deadline_ns() == s + 50 * kMs);
  t = p.wait();
  CHECK(t.k == 1);
  CHECK(t.deadline_ns == s + 50 * kMs);
  // Ending exactly on the next release is on time.
  f = p.finish(s + 100 * kMs, 100 * kMs);
  CHECK_FALSE(f.overrun);
  t = p.wait();
  CHECK(t.deadline_ns == s + 100 * kMs);
  // Ending 2.2 periods late: three releases were missed and are skipped; ticks stay consecutive.
  f = p.finish(s + 150 * kMs + 110 * kMs, 100 * kMs);
  CHECK(f.overrun);
  CHECK(f.skipped == 3);
  CHECK(p.next_deadline_ns() == s + 300 * kMs);
  t = p.wait();
  CHECK(t.k == 3);
  CHECK(t.deadline_ns == s + 300 * kMs);
  // A new control period applies from the next release.
  f = p.finish(s + 301 * kMs, 200 * kMs);
  CHECK_FALSE(f.overrun);
  CHECK(p.period_ns() == 100 * kMs);
  CHECK(p.next_deadline_ns() == s + 400 * kMs);
}

namespace {

ClockTick running(std::uint64_t mission, std::uint64_t tick, std::int64_t period_ns = 100 * kMs) {
  ClockTick c;
  c.vehicle_id = 1;
  c.state = ClockTick::State::running;
  c.mission_id = mission;
  c.tick = tick;
  c.stamp_ns = static_cast<std::int64_t>(tick) * period_ns;
  c.period_ns = period_ns;
  return c;
}

}  // namespace

TEST_CASE("lockstep pacer: one step per new (mission, tick) of a running mission, first notices once", "[executive][pacer]") {
  LockstepPacer p;
  ClockTick c = running(1, 0);
  LockstepPacer::Decision d = p.on_clock(c, 100 * kMs);
  CHECK(d.step);
  CHECK_FALSE(d.finished);
  CHECK_FALSE(d.period_mismatch);
  p.stepped(c);
  CHECK_FALSE(p.on_clock(c, 100 * kMs).step);  // the same tick again
  CHECK(p.on_clock(running(1, 1), 100 * kMs).step);
  CHECK(p.on_clock(running(2, 0), 100 * kMs).step);  // another mission's tick 0
  // Not running: no step.
  ClockTick other = running(1, 5);
  other.state = ClockTick::State::other;
  CHECK_FALSE(p.on_clock(other, 100 * kMs).step);
  // Finished: said once per mission.
  ClockTick fin = running(1, 6);
  fin.state = ClockTick::State::finished;
  d = p.on_clock(fin, 100 * kMs);
  CHECK(d.finished);
  CHECK_FALSE(d.step);
  CHECK_FALSE(p.on_clock(fin, 100 * kMs).finished);
  // A simulator on another period: stepped anyway, said once per mission.
  d = p.on_clock(running(3, 0, 50 * kMs), 100 * kMs);
  CHECK(d.step);
  CHECK(d.period_mismatch);
  CHECK_FALSE(p.on_clock(running(3, 1, 50 * kMs), 100 * kMs).period_mismatch);
  CHECK(p.on_clock(running(4, 0, 50 * kMs), 100 * kMs).period_mismatch);
}

TEST_CASE("lockstep sync rule: the announced state seq, threat generation and plan of this mission", "[executive][pacer]") {
  ClockTick c = running(1, 3);
  SeenInputs seen;
  seen.has_mission = true;
  seen.mission_id = 1;
  CHECK(synced(c, seen));  // nothing announced
  c.state_seq = 4;
  c.threat_generation = 2;
  c.plan_id = 2;
  CHECK_FALSE(synced(c, seen));
  FixedText<160> why;
  describe_missing(c, seen, why);
  CHECK(std::string(why.view()) == "vehicle state seq 4 (seen 0) threat generation 2 (seen 0) mission 1 plan 2");
  seen.state_seq = 4;
  seen.threat_generation = 3;
  seen.plan_id = 2;
  CHECK(synced(c, seen));
  seen.mission_id = 2;  // the plan is another mission's
  CHECK_FALSE(synced(c, seen));
  seen.mission_id = 1;
  seen.has_mission = false;
  CHECK_FALSE(synced(c, seen));
  c.plan_id = 0;  // no plan announced: no mission needed
  CHECK(synced(c, seen));
}

TEST_CASE("lockstep pacer: the tick stepped last again is a repeat to answer once more, an older one nothing", "[executive][pacer]") {
  LockstepPacer p;
  const ClockTick t4 = running(1, 4);
  REQUIRE(p.on_clock(t4, 100 * kMs).step);
  CHECK_FALSE(p.on_clock(t4, 100 * kMs).repeat);  // not stepped yet: not a repeat
  p.stepped(t4);
  LockstepPacer::Decision d = p.on_clock(t4, 100 * kMs);
  CHECK(d.repeat);
  CHECK_FALSE(d.step);
  d = p.on_clock(running(1, 3), 100 * kMs);  // an old tick sent again late
  CHECK_FALSE(d.step);
  CHECK_FALSE(d.repeat);
  d = p.on_clock(running(1, 5), 100 * kMs);
  CHECK(d.step);
  CHECK_FALSE(d.repeat);
  CHECK(p.on_clock(running(2, 3), 100 * kMs).step);  // another mission's lower tick is new
}

TEST_CASE("lockstep sync rule: a fleet's clock waits for no other vehicle's state sample, their states are in it", "[executive][pacer]") {
  ClockTick c = running(1, 3);
  c.state_seq = 4;
  c.sky[0] = {2, 10};
  c.sky[1] = {5, 7};
  c.sky_count = 2;
  SeenInputs seen;  // no state of vehicle 2 or 5 taken
  seen.state_seq = 3;
  CHECK_FALSE(synced(c, seen));  // its own vehicle's state is still awaited
  FixedText<160> why;
  describe_missing(c, seen, why);
  CHECK(std::string(why.view()) == "vehicle state seq 4 (seen 3) ");
  seen.state_seq = 4;
  CHECK(synced(c, seen));
}

namespace {

// A sync source on a fake clock: inputs appear after `polls_until_seen` polls; wait() advances
// the clock by what it was asked to wait.
struct FakeSource final : SyncSource {
  SeenInputs now_seen;
  SeenInputs later;
  int polls = 0;
  int polls_until_seen = 1 << 30;
  std::int64_t clock_ns = 0;
  std::int64_t longest_wait_ns = 0;
  bool stop_on_wait = false;
  SeenInputs seen() const noexcept override { return now_seen; }
  void poll() noexcept override {
    if (++polls >= polls_until_seen) now_seen = later;
  }
  bool wait(std::int64_t max_ns) noexcept override {
    longest_wait_ns = std::max(longest_wait_ns, max_ns);
    clock_ns += max_ns;
    return !stop_on_wait;
  }
  std::int64_t now_ns() const noexcept override { return clock_ns; }
};

}  // namespace

TEST_CASE("lockstep sync wait: at once when synced, polls until the inputs come, gives up at the timeout", "[executive][pacer]") {
  ClockTick c = running(1, 0);
  c.state_seq = 1;
  SECTION("already synced: no poll, no wait") {
    FakeSource src;
    src.now_seen.state_seq = 1;
    CHECK(LockstepPacer::sync(c, src, 2000 * kMs) == LockstepPacer::Sync::synced);
    CHECK(src.polls == 0);
    CHECK(src.clock_ns == 0);
  }
  SECTION("the state comes on the third poll") {
    FakeSource src;
    src.later.state_seq = 1;
    src.polls_until_seen = 3;
    CHECK(LockstepPacer::sync(c, src, 2000 * kMs) == LockstepPacer::Sync::synced);
    CHECK(src.polls == 3);
    CHECK(src.clock_ns == 2 * LockstepPacer::kSyncSlice_ns);
  }
  SECTION("it never comes: timed out after the timeout, in slices") {
    FakeSource src;
    CHECK(LockstepPacer::sync(c, src, 2000 * kMs) == LockstepPacer::Sync::timed_out);
    CHECK(src.clock_ns == 2000 * kMs);
    CHECK(src.longest_wait_ns == LockstepPacer::kSyncSlice_ns);
    CHECK(src.polls == 2000 / 10 + 1);
  }
  SECTION("a stop ends the wait") {
    FakeSource src;
    src.stop_on_wait = true;
    CHECK(LockstepPacer::sync(c, src, 2000 * kMs) == LockstepPacer::Sync::stopped);
    CHECK(src.polls == 1);
  }
}
