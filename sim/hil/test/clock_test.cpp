// The clocks (clock.hpp) over a scripted flight, no DDS: which ticks are published, which
// command flies which period, what waits for what, and how each ends. The script plays the
// executives and the planner: things "arrive" on take(), counted in takes, never in wall time.
// The flight loop (sim/flight loop.hpp) is the real one, over terrain-20's vehicle(s).
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <functional>
#include <map>
#include <set>
#include <thread>
#include <vector>

#include "hexnav/hil/clock.hpp"
#include "library.hpp"

using namespace hexnav;
using namespace hexnav::hil;
using executive::Mode;

namespace {

struct Flown {
  double t;
  Command c;
};

class ScriptedFlight final : public ClockedFlight {
 public:
  // Lockstep: the executive answers tick k with command(k) unless k is in skip.
  std::set<long> skip;
  std::function<Command(long)> command = [](long k) {
    Command c;
    c.seq = static_cast<std::uint64_t>(k) + 1;
    c.tick = static_cast<std::uint64_t>(k);
    c.rates = {static_cast<double>(k), 0.0};
    c.mode = Mode::following;
    c.cycle_us = 10.0 + static_cast<double>(k);
    return c;
  };
  // Lockstep: tick k's first writes are lost: its command comes only after lost[k] resends.
  std::map<long, int> lost;
  // Replan request id -> takes after which its answer (and the request) have come.
  std::map<std::uint32_t, int> answer_after;
  std::map<std::uint32_t, int> request_after;
  // The command says arrived from this tick on (the loop ends the flight there, before moving).
  long decided_at = -1;
  // Called from publish_tick (e.g. to set stop).
  std::function<void(long)> on_publish;

  std::vector<long> published;
  std::vector<double> published_t;
  std::vector<Flown> flown;
  std::vector<std::pair<std::uint32_t, double>> replans;
  std::vector<std::size_t> published_at_replan;  // ticks published when each replan was recorded
  std::vector<double> cycles;
  int takes = 0;

  void take() override {
    ++takes;
    const auto l = lost.find(awaited_);
    const bool still_lost = l != lost.end() && resends_of(awaited_) < l->second;
    if (awaited_ >= 0 && !tick_cmd_ && skip.count(awaited_) == 0 && answered_tick_ != awaited_ && !still_lost) {
      tick_cmd_ = decide(command(awaited_));
      answered_tick_ = awaited_;
    }
    if (realtime && !published.empty()) newest_ = decide(command(published.back()));
  }
  Command decide(Command c) const {
    if (decided_at >= 0 && static_cast<long>(c.tick) >= decided_at && c.seq != 0) c.mode = Mode::arrived;
    return c;
  }
  // Nothing arrives by itself: a WaitSet wait that times out (kept short, the script counts takes).
  void wait_data(std::chrono::nanoseconds max) override { std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(max, std::chrono::milliseconds(1))); }
  void expect_tick(std::size_t, long k) override {
    awaited_ = k;
    tick_cmd_.reset();
  }
  const std::optional<Command>& tick_command(std::size_t) const override { return tick_cmd_; }
  const std::optional<Command>& newest_command(std::size_t) const override { return newest_; }
  void publish_tick(long k, double t) override {
    published.push_back(k);
    published_t.push_back(t);
    if (on_publish) on_publish(k);
  }
  void resend_tick() override { resent.push_back(published.back()); }
  int resends_of(long k) const { return static_cast<int>(std::count(resent.begin(), resent.end(), k)); }
  std::vector<long> resent;  // the tick sent again, each time
  bool answered(std::size_t, std::uint32_t id) const override {
    const auto a = answer_after.find(id);
    return a != answer_after.end() && takes >= a->second;
  }
  bool request_seen(std::size_t, std::uint32_t id) const override {
    const auto a = request_after.find(id);
    return a != request_after.end() && takes >= a->second;
  }
  void record_replan(std::size_t, std::uint32_t id, double t) override {
    replans.emplace_back(id, t);
    published_at_replan.push_back(published.size());
  }
  void flying(std::size_t, double t, const Command& c, bool failsafe) override {
    failsafes += failsafe ? 1 : 0;
    if (!failsafe) cycles.push_back(c.cycle_us);
    flown.push_back({t, c});
  }

  bool realtime = false;
  int failsafes = 0;  // periods flown with the fail-safe

 private:
  long awaited_ = -1;
  long answered_tick_ = -1;
  std::optional<Command> tick_cmd_;
  std::optional<Command> newest_;
};

// The clock's options and the loop's time limit in ticks.
struct Opts : ClockOptions {
  long steps = 0;
};

Opts lockstep_options(long steps) {
  Opts o;
  o.step_timeout_s = 0.05;
  o.plan_timeout_s = 5.0;
  o.steps = steps;
  return o;
}

// The loop the clocks fly: terrain-20's one vehicle (0.1 s periods), `steps` ticks of time limit.
struct Loop {
  explicit Loop(long steps) : scenario(hexnav::test::load("terrain-20")) {
    config = *executive::ExecutiveConfig::from_overrides(scenario.uav, scenario.source);
    loop.add(std::make_unique<flight::LoopVehicle>(scenario, std::nullopt, config, 0.0, 10.0, model));
    loop.vehicles().front()->rec.set_plan({scenario.start, scenario.goal}, 0.0);
    loop.launch((static_cast<double>(steps) - 0.5) * 0.1);
  }
  Scenario scenario;
  executive::ExecutiveConfig config;
  VehicleModel model{VehicleLimits{}};
  flight::FlightLoop loop;
};

ClockRun run_lockstep(ScriptedFlight& f, const Opts& o, const Log& log, const std::atomic<bool>* stop) {
  Loop l(o.steps);
  return hexnav::hil::run_lockstep(l.loop, f, o, log, stop);
}
ClockRun run_realtime(ScriptedFlight& f, const Opts& o, const std::atomic<bool>* stop) {
  Loop l(o.steps);
  return hexnav::hil::run_realtime(l.loop, f, o, stop);
}

}  // namespace

TEST_CASE("lockstep clock: every tick published, its own command flown over it, in order, to the time limit", "[hil][clock]") {
  ScriptedFlight f;
  const ClockRun run = run_lockstep(f, lockstep_options(5), {}, nullptr);
  CHECK(f.published == std::vector<long>{0, 1, 2, 3, 4});
  REQUIRE(f.flown.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    INFO("tick " << k);
    CHECK(f.published_t[k] == Approx(0.1 * static_cast<double>(k)));
    CHECK(f.flown[k].t == Approx(0.1 * static_cast<double>(k)));
    CHECK(f.flown[k].c.tick == k);
  }
  CHECK(run.commands == 5);
  CHECK(f.cycles == std::vector<double>{10, 11, 12, 13, 14});
  CHECK(run.latency_us.count == 5);
  CHECK(run.step_timeouts == 0);
  CHECK(run.plan_waits == 0);
  CHECK(run.early_end.empty());
  CHECK_FALSE(run.interrupted);
  CHECK(run.end_mode == Mode::following);
}

TEST_CASE("lockstep clock: a missed command flies the previous one again, three in a row end the mission", "[hil][clock]") {
  std::vector<std::string> lines;
  const Log log = [&](const std::string& l) { lines.push_back(l); };
  SECTION("one missed") {
    ScriptedFlight f;
    f.skip = {2};
    const ClockRun run = run_lockstep(f, lockstep_options(5), log, nullptr);
    CHECK(run.step_timeouts == 1);
    CHECK(run.commands == 4);
    REQUIRE(f.flown.size() == 5);
    CHECK(f.flown[2].c.tick == 1);  // tick 1's command again
    CHECK(f.flown[2].t == Approx(0.2));
    CHECK(f.flown[3].c.tick == 3);
    REQUIRE(lines.size() == 1);
    CHECK_THAT(lines[0], Catch::StartsWith("tick 2 (t 0.2") && Catch::Contains("(1 in a row)"));
    CHECK(run.early_end.empty());
  }
  SECTION("three in a row") {
    ScriptedFlight f;
    f.skip = {2, 3, 4};
    const ClockRun run = run_lockstep(f, lockstep_options(10), log, nullptr);
    CHECK(run.step_timeouts == 3);
    CHECK(run.early_end == "executive not responding");
    CHECK(f.published == std::vector<long>{0, 1, 2, 3, 4});
    CHECK(f.flown.size() == 4);  // ticks 0..3; the third miss ends it before flying
    CHECK(lines.size() == 3);
  }
  SECTION("before any command: at rest and idle") {
    ScriptedFlight f;
    f.skip = {0};
    const ClockRun run = run_lockstep(f, lockstep_options(2), log, nullptr);
    REQUIRE(f.flown.size() == 2);
    CHECK(f.flown[0].c.seq == 0);
    CHECK(f.flown[0].c.rates.v_mps == 0.0);
    CHECK(f.flown[0].c.mode == Mode::idle);
    CHECK(run.commands == 1);
  }
}

TEST_CASE("lockstep clock: a replan request stops simulated time until its answer and the request are in", "[hil][clock]") {
  ScriptedFlight f;
  // Tick 2's command carries request 1, tick 5's requests 2 and 3 at once.
  f.command = [base = f.command](long k) {
    Command c = base(k);
    c.replan_request_id = k < 2 ? 0 : k < 5 ? 1 : 3;
    return c;
  };
  f.answer_after = {{1, 20}, {2, 40}, {3, 41}};
  f.request_after = {{1, 25}, {2, 0}, {3, 0}};
  const ClockRun run = run_lockstep(f, lockstep_options(7), {}, nullptr);
  REQUIRE(f.replans.size() == 3);
  CHECK(f.replans[0].first == 1);
  CHECK(f.replans[0].second == Approx(0.2));
  CHECK(f.replans[1].first == 2);
  CHECK(f.replans[1].second == Approx(0.5));
  CHECK(f.replans[2].first == 3);
  // No tick was published while waiting: recorded right after tick 2 (and 5) was published.
  CHECK(f.published_at_replan == std::vector<std::size_t>{3, 6, 6});
  CHECK(f.takes >= 41);
  CHECK(run.plan_waits == 3);
  CHECK(run.replans == 3);
  CHECK(f.flown.size() == 7);  // waiting cost no simulated time: every tick still flown
  CHECK(run.early_end.empty());
}

TEST_CASE("lockstep clock: no answer to a replan within the plan timeout ends the mission", "[hil][clock]") {
  ScriptedFlight f;
  f.command = [base = f.command](long k) {
    Command c = base(k);
    c.replan_request_id = k >= 1 ? 1 : 0;
    return c;
  };
  Opts o = lockstep_options(10);
  o.plan_timeout_s = 0.05;
  const ClockRun run = run_lockstep(f, o, {}, nullptr);
  CHECK_THAT(run.early_end, Catch::StartsWith("planner not responding (no answer to replan request 1 within"));
  CHECK(f.flown.size() == 1);  // tick 0 only: tick 1 asked and never got an answer
  CHECK(f.replans.empty());
  CHECK(run.plan_waits == 1);
}

TEST_CASE("lockstep clock: stop ends it as interrupted, and the command's decision ends it without flying", "[hil][clock]") {
  SECTION("stop while waiting for a command") {
    std::atomic<bool> stop{false};
    ScriptedFlight f;
    f.skip = {3};
    f.on_publish = [&](long k) {
      if (k == 3) stop = true;
    };
    const ClockRun run = run_lockstep(f, lockstep_options(10), {}, &stop);
    CHECK(run.interrupted);
    CHECK(run.step_timeouts == 0);
    CHECK(f.flown.size() == 3);
  }
  SECTION("arrived at tick 4") {
    ScriptedFlight f;
    f.decided_at = 4;
    const ClockRun run = run_lockstep(f, lockstep_options(10), {}, nullptr);
    CHECK(f.published.size() == 5);
    CHECK(f.flown.size() == 4);
    CHECK(run.commands == 5);
  }
}

TEST_CASE("real-time clock: period k - 1 flown with the newest command at release k, then tick k published", "[hil][clock]") {
  ScriptedFlight f;
  f.realtime = true;
  Opts o = lockstep_options(5);
  o.speed = 1000.0;  // 0.1 ms periods
  o.step_timeout_s = 5.0;
  const ClockRun run = run_realtime(f, o, nullptr);
  CHECK(f.published == std::vector<long>{0, 1, 2, 3, 4});
  REQUIRE(f.flown.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    INFO("period " << k);
    CHECK(f.flown[k].t == Approx(0.1 * static_cast<double>(k)));
    CHECK(f.flown[k].c.tick == k);  // the newest: the answer to the tick just published
  }
  CHECK(run.commands == 5);
  CHECK(run.jitter_us.count == 5);  // releases 1..5
  CHECK(run.work_us.count == 5);    // ticks 0..4
  CHECK(run.latency_us.count == 0);
  CHECK(run.early_end.empty());
}

TEST_CASE("real-time clock: no new command for the step timeout ends it, executive not responding", "[hil][clock]") {
  ScriptedFlight f;
  f.realtime = true;
  f.command = [](long) {
    Command c;  // the same command (seq 7) over and over: nothing new
    c.seq = 7;
    c.mode = Mode::following;
    return c;
  };
  Opts o = lockstep_options(1'000'000);
  o.speed = 100.0;  // 1 ms periods
  o.step_timeout_s = 0.03;
  const ClockRun run = run_realtime(f, o, nullptr);
  CHECK(run.early_end == "executive not responding");
  CHECK(run.commands == 1);
  CHECK(f.flown.size() + 1 == f.published.size());
}

TEST_CASE("real-time clock: replan answers recorded in request order as they come, the unanswered at the end", "[hil][clock]") {
  ScriptedFlight f;
  f.realtime = true;
  // Tick 0's answer carries requests 1 and 2 (first flown over period 0), tick 3's request 3.
  f.command = [](long k) {
    Command c;
    c.seq = static_cast<std::uint64_t>(k) + 1;
    c.tick = static_cast<std::uint64_t>(k);
    c.mode = Mode::following;
    c.replan_request_id = k < 3 ? 2 : 3;
    return c;
  };
  f.answer_after = {{2, 3}, {1, 5}};  // 2 overtakes 1; 3 never answered
  Opts o = lockstep_options(8);
  o.speed = 1000.0;
  o.step_timeout_s = 5.0;
  const ClockRun run = run_realtime(f, o, nullptr);
  REQUIRE(f.replans.size() == 3);
  CHECK(f.replans[0].first == 1);
  CHECK(f.replans[1].first == 2);
  CHECK(f.replans[0].second == Approx(0.0));
  CHECK(f.replans[1].second == Approx(0.0));
  CHECK(f.published_at_replan[0] == f.published_at_replan[1]);  // 2 waited for 1
  CHECK(f.replans[2].first == 3);
  CHECK(f.replans[2].second == Approx(0.3));
  CHECK(f.published_at_replan[2] == f.published.size());  // at the end
  CHECK(run.replans == 3);
}

TEST_CASE("real-time clock: stop ends it as interrupted", "[hil][clock]") {
  std::atomic<bool> stop{false};
  ScriptedFlight f;
  f.realtime = true;
  f.on_publish = [&](long k) {
    if (k == 2) stop = true;
  };
  Opts o = lockstep_options(100);
  o.speed = 1000.0;
  const ClockRun run = run_realtime(f, o, &stop);
  CHECK(run.interrupted);
  CHECK(f.published.size() == 3);
  CHECK(f.flown.size() == 2);
}

TEST_CASE("lockstep clock: an overdue answer makes the clock send the same tick again until it comes, never a new one", "[hil][clock]") {
  ScriptedFlight f;
  f.lost = {{1, 1}, {3, 4}};  // tick 1 answered after one resend, tick 3 after four
  Opts o = lockstep_options(5);
  o.step_timeout_s = 5.0;  // the resends, not the timeout, bring the answers
  const ClockRun run = run_lockstep(f, o, {}, nullptr);
  CHECK(f.published == std::vector<long>{0, 1, 2, 3, 4});  // each tick written once as new
  CHECK(f.resent == std::vector<long>{1, 3, 3, 3, 3});       // and again only while unanswered
  CHECK(run.resends == 5);
  CHECK(run.step_timeouts == 0);
  REQUIRE(f.flown.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) CHECK(f.flown[k].c.tick == k);  // every period its own tick's command
}

TEST_CASE("lockstep clock: under packet loss every tick goes out with copies, and alone again when the loss is gone", "[hil][clock]") {
  // Ticks 0-999 lose their first writes one tick in two; ticks 1000-2199 lose nothing.
  const long n = 2200;
  std::vector<std::string> lines;
  const Log log = [&](const std::string& l) { lines.push_back(l); };
  ScriptedFlight f;
  for (long k = 0; k < 1000; k += 2) f.lost[k] = 1;
  Opts o = lockstep_options(n);
  o.step_timeout_s = 5.0;
  const ClockRun run = run_lockstep(f, o, log, nullptr);
  REQUIRE(f.published.size() == static_cast<std::size_t>(n));  // each tick written once as new
  REQUIRE(f.flown.size() == static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    INFO("tick " << k);
    REQUIRE(f.published[static_cast<std::size_t>(k)] == k);
    CHECK(f.flown[static_cast<std::size_t>(k)].c.tick == static_cast<std::uint64_t>(k));  // its own tick's command
  }
  CHECK(run.step_timeouts == 0);
  // No copies before the 256th tick; at it (32 % of the recent ticks sent again) they start:
  // tick 256 goes out with its copies, and a lost tick among the next is answered without a
  // timed resend (its copies are its one resend).
  REQUIRE(run.copied > 0);
  for (long k = 1; k < 255; k += 2) CHECK(f.resends_of(k) == 0);
  for (long k = 256; k < 300; ++k) {
    INFO("tick " << k);
    CHECK(f.resends_of(k) == 1);
  }
  CHECK(run.resends < 500);  // fewer timed resends than lost ticks
  CHECK(run.resends + run.copied == static_cast<long>(f.resent.size()));
  // Once the loss is gone the share falls under 5 % and ticks go out alone again.
  for (long k = n - 100; k < n; ++k) CHECK(f.resends_of(k) == 0);
  const auto said = [&](const std::string& what) {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.rfind(what, 0) == 0; });
  };
  CHECK(said("packet loss: "));
  CHECK(said("packet loss gone: "));
}

TEST_CASE("lockstep clock: without loss, or with copies_above 0, no tick goes out with copies", "[hil][clock]") {
  ScriptedFlight lossless;
  const ClockRun a = run_lockstep(lossless, lockstep_options(600), {}, nullptr);
  CHECK(a.copied == 0);
  CHECK(lossless.resent.empty());
  ScriptedFlight lossy;
  for (long k = 0; k < 600; k += 2) lossy.lost[k] = 1;
  Opts o = lockstep_options(600);
  o.step_timeout_s = 5.0;
  o.copies_above = 0.0;
  const ClockRun b = run_lockstep(lossy, o, {}, nullptr);
  CHECK(b.copied == 0);
  CHECK(b.resends == 300);  // each lost tick sent again once, on its overdue answer
}

TEST_CASE("lockstep clock: an answer that never comes is sent again at growing gaps, then times out", "[hil][clock]") {
  ScriptedFlight f;
  f.skip = {0, 1, 2};
  Opts o = lockstep_options(5);
  o.step_timeout_s = 0.2;
  o.resend_first_s = 0.001;
  o.resend_max_s = 0.02;  // a longer cap than the default, to see the doubling
  const ClockRun run = run_lockstep(f, o, {}, nullptr);
  CHECK(run.early_end == "executive not responding");
  CHECK(run.step_timeouts == 3);
  // Gaps of 1, 2, 4, 8, 16, then 20 ms (never shorter): at most 15 resends in 200 ms per tick.
  CHECK(run.resends >= 3);
  CHECK(run.resends <= 3 * 15);
}

TEST_CASE("start-up wait: the request is written again each interval until answered, never once answered or past the deadline",
          "[hil][clock]") {
  ScriptedFlight f;
  int agains = 0;
  // Answered once it has been written again three times: exactly three, then done.
  const auto far = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  CHECK(wait_for_repeating(f, nullptr, far, [&] { return agains >= 3; }, [&] { ++agains; }, std::chrono::milliseconds(2)));
  CHECK(agains == 3);
  // Answered at once: never written again.
  agains = 0;
  CHECK(wait_for_repeating(f, nullptr, far, [] { return true; }, [&] { ++agains; }, std::chrono::milliseconds(2)));
  CHECK(agains == 0);
  // Past the deadline: not answered, never written again.
  CHECK_FALSE(wait_for_repeating(f, nullptr, std::chrono::steady_clock::now() - std::chrono::seconds(1), [] { return false; },
                                 [&] { ++agains; }, std::chrono::milliseconds(2)));
  CHECK(agains == 0);
  // Stopped: not answered, never written again.
  std::atomic<bool> stop{true};
  CHECK_FALSE(wait_for_repeating(f, &stop, far, [] { return false; }, [&] { ++agains; }, std::chrono::milliseconds(2)));
  CHECK(agains == 0);
}
