// The simulator over DDS against a test participant that plays the mission planner and a
// lockstep executive in-process (mission_player.hpp: the executive core stepping once per SimClock
// tick, the planner answering with flight::exact_planner / replan_around as hexnav fly does), every case
// on its own DDS domain (40..46, 49) on loopback. Every sample the player sees is recorded and the
// cases assert on those histories. Nothing here waits by sleeping: the player holds a command or
// an answer back for a while (a slow executive or planner) while watching the clock, and the
// verdicts are what it saw then, never how long anything took.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>

#include "library.hpp"
#include "mission_player.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/hil/simulator.hpp"

using namespace hexnav;
using namespace hexnav::dds;
using namespace std::chrono_literals;
using hil::ClockMode;
using hil::SimOptions;
using hil::SimOutcome;
using hil::test::Player;
using hil::test::PlayerConfig;

namespace {

using hexnav::test::load;

executive::ExecutiveConfig config_of(const Scenario& s) { return *executive::ExecutiveConfig::from_overrides(s.uav, s.source); }

SimOptions options(int domain) {
  SimOptions o;
  o.domain = domain;
  o.open_domain = false;
  o.mission_id = 1000 + static_cast<std::uint64_t>(domain);
  o.algo = hil::Algorithm::exact;
  o.quiet = true;
  return o;
}

// Runs the simulator against a player on its own domain; the player's histories stay readable.
struct Run {
  Run(int domain_id, const Scenario& s, SimOptions o, PlayerConfig cfg = {})
      : domain(domain_id, loopback_config_xml()), player(domain_id, std::move(cfg)) {
    const hil::Log log = [](const std::string& line) { UNSCOPED_INFO("sim: " << line); };
    outcome = hil::run_mission(o, s, config_of(s), log);
    player.finish(10s);
  }
  Domain domain;
  Player player;
  SimOutcome outcome;
};

// hexnav fly with the exact planner: the reference record.
flight::FlightResult fly_reference(const Scenario& s, double max_time_s = 0.0) {
  flight::FlightOptions o;
  o.exec = config_of(s);
  o.max_time_s = max_time_s;
  auto r = flight::fly(s, o, flight::exact_planner());
  REQUIRE(r.ok());
  return std::move(*r);
}

void check_same_flight(const flight::FlightResult& sim, const flight::FlightResult& fly) {
  CHECK(flight::trajectory_csv(sim) == flight::trajectory_csv(fly));
  CHECK(sim.reached == fly.reached);
  CHECK(sim.end_reason == fly.end_reason);
  CHECK(sim.cost.cost == fly.cost.cost);
  CHECK(sim.subpath_times_s == fly.subpath_times_s);
  CHECK(sim.min_clearance_m == fly.min_clearance_m);
  CHECK(sim.violations == fly.violations);
  CHECK(sim.replans == fly.replans);
  CHECK(sim.plan_gap_pct == fly.plan_gap_pct);  // plan 1's certificate over the wire
  REQUIRE(sim.replan_events.size() == fly.replan_events.size());
  for (std::size_t i = 0; i < sim.replan_events.size(); ++i) {
    const auto& a = sim.replan_events[i];
    const auto& b = fly.replan_events[i];
    CHECK(a.t_s == b.t_s);
    CHECK(a.reason == b.reason);
    CHECK(a.from == b.from);
    CHECK(a.ok == b.ok);
    CHECK(a.message == b.message);
    CHECK(a.cells == b.cells);
    CHECK(a.gap_pct == b.gap_pct);  // the certificate came over the wire (exact: 0)
    CHECK(a.deadline_hit == b.deadline_hit);
  }
  REQUIRE(sim.popups.size() == fly.popups.size());
  for (std::size_t i = 0; i < sim.popups.size(); ++i) {
    CHECK(sim.popups[i].appeared_s == fly.popups[i].appeared_s);
    CHECK(sim.popups[i].deferred == fly.popups[i].deferred);
  }
}

// Pop-ups that make terrain-20's flight replan (one on the key node [15, 5]) and avoid.
Scenario terrain20_with_popups() {
  Scenario s = load("terrain-20");
  const Grid& g = s.map.grid();
  s.popups = {{"on-key", g.center({15, 5}), 700.0, 100.0}, {"mid", {12000, 16454.5}, 500.0, 300.0}};
  return s;
}

}  // namespace

TEST_CASE("lockstep: one command per tick, and the flight is hexnav fly's, replan and pop-ups included", "[hil][dds]") {
  const Scenario s = terrain20_with_popups();
  Run run(40, s, options(40));
  INFO(run.outcome.error << run.player.error);
  REQUIRE(run.outcome.result);
  CHECK(run.outcome.exit_code == 0);
  const flight::FlightResult fly = fly_reference(s);
  CHECK(fly.replans == 1);
  check_same_flight(*run.outcome.result, fly);

  REQUIRE(run.player.done());
  const auto& clocks = run.player.clocks;
  REQUIRE(clocks.size() >= 2);
  // Ticks 0, 1, 2, ... each once, then SIM_FINISHED; one command for every tick.
  for (std::size_t i = 0; i + 1 < clocks.size(); ++i) {
    INFO("clock " << i);
    CHECK(clocks[i].tick == i);
    CHECK(clocks[i].state == hexnav_msg_SIM_RUNNING);
    CHECK(clocks[i].mode == hexnav_msg_CLOCK_MODE_LOCKSTEP);
    CHECK(clocks[i].mission_id == 1040);
    CHECK(clocks[i].period_ns == 100'000'000);
  }
  CHECK(clocks.back().state == hexnav_msg_SIM_FINISHED);
  const hil::DdsStats& d = run.outcome.dds;
  CHECK(d.ticks == static_cast<long>(clocks.size()) - 1);
  CHECK(d.commands == d.ticks);
  CHECK(static_cast<long>(run.player.answered.size()) == d.ticks);
  CHECK(d.step_timeouts == 0);
  CHECK(d.ignored_commands == 0);
  CHECK(d.latency_us.count == d.ticks);
  CHECK(d.latency_us.p50 > 0.0);
  CHECK(d.plan_waits == 1);
  // Every clock announces the state written before it; the plan it announces went up at the replan.
  REQUIRE(run.player.states.size() == clocks.size() - 1);
  for (std::size_t i = 0; i + 1 < clocks.size(); ++i) {
    CHECK(clocks[i].state_seq == run.player.states[i].seq);
    CHECK(clocks[i].stamp_ns == run.player.states[i].stamp_ns);
  }
  CHECK(clocks.front().plan_id == 1);
  CHECK(clocks[clocks.size() - 2].plan_id == 2);
  CHECK(clocks.front().threat_generation == 0);
  CHECK(clocks[clocks.size() - 2].threat_generation == 2);
  // Both pop-ups reported once, and disposed at the end.
  CHECK(run.player.threat_reports == 2);
  CHECK(run.player.threat_disposals == 2);
  CHECK(run.player.mission_source == s.source);
  CHECK(run.player.mission_name == s.name);
}

TEST_CASE("lockstep: the clock waits for a held-back command and for the planner's answer", "[hil][dds]") {
  Scenario s = load("terrain-20");
  // On key node 1 of the exact (fewest-turn) plan ([7, 3]) at t = 1 s: a replan at once.
  s.popups = {{"on-key-1", s.map.grid().center({7, 3}), 300.0, 1.0}};
  SimOptions o = options(41);
  o.max_time_s = 20.0;
  PlayerConfig cfg;
  cfg.delay_tick = 15;
  cfg.delay_ms = 300;
  cfg.replan_delay_ms = 300;
  Run run(41, s, o, cfg);
  INFO(run.outcome.error << run.player.error);
  REQUIRE(run.outcome.result);
  REQUIRE(run.player.done());
  // No tick came while the command or the answer was held back.
  CHECK_FALSE(run.player.clock_ran_ahead);
  CHECK_FALSE(run.player.clock_ran_ahead_of_plan);
  CHECK(run.player.replans_held == 1);
  const hil::DdsStats& d = run.outcome.dds;
  // The simulator's clock was written before the hold began and the command taken after it ended.
  CHECK(run.player.held_us > 0.0);
  CHECK(d.latency_us.max >= run.player.held_us);
  CHECK(d.step_timeouts == 0);
  CHECK(d.plan_waits == 1);
  CHECK(d.plan_wait_ms > 0.0);
  // Waiting costs no simulated time: still hexnav fly's flight.
  const flight::FlightResult fly = fly_reference(s, 20.0);
  REQUIRE(fly.replan_events.size() == 1);
  CHECK(fly.replan_events[0].t_s == Approx(1.0));
  check_same_flight(*run.outcome.result, fly);
  CHECK(run.outcome.result->end_reason == "time limit");
  CHECK(run.outcome.exit_code == 1);  // not reached
}

TEST_CASE("lockstep: withheld state means no VehicleState and state_seq 0 in the window, and the executive holds", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  SimOptions o = options(42);
  o.max_time_s = 12.0;
  o.withhold_from_s = 5.0;
  o.withhold_to_s = 7.0;
  Run run(42, s, o);
  INFO(run.outcome.error << run.player.error);
  REQUIRE(run.outcome.result);
  REQUIRE(run.player.done());
  int withheld = 0;
  for (const auto& c : run.player.clocks) {
    if (c.state != hexnav_msg_SIM_RUNNING) continue;
    const double t = static_cast<double>(c.stamp_ns) * 1e-9;
    if (t >= 5.0 - 1e-9 && t < 7.0 - 1e-9) {
      CHECK(c.state_seq == 0);
      ++withheld;
    } else {
      CHECK(c.state_seq != 0);
    }
  }
  CHECK(withheld == 20);
  CHECK(run.outcome.dds.withheld_states == 20);
  for (const auto& st : run.player.states) {
    const double t = static_cast<double>(st.stamp_ns) * 1e-9;
    CHECK_FALSE((t >= 5.0 - 1e-9 && t < 7.0 - 1e-9));
  }
  CHECK(run.player.states.size() == run.player.clocks.size() - 1 - 20);
  // The state goes stale 0.35 s after the last one (4.9 s): holding from the command of 5.3 s
  // (recorded at 5.4 s) until the state is back (7.0 s, recorded at 7.1 s).
  int holding = 0, not_holding = 0;
  for (const auto& smp : run.outcome.result->samples) {
    if (smp.t_s > 5.35 && smp.t_s < 7.05) (smp.mode == executive::Mode::holding ? holding : not_holding) += 1;
    if (smp.t_s > 7.25 && smp.t_s < 12.0) CHECK(smp.mode != executive::Mode::holding);
  }
  CHECK(holding == 17);
  CHECK(not_holding == 0);
  CHECK(run.outcome.result->violations == 0);
}

TEST_CASE("lockstep: a missed command is counted and the previous one flown, three in a row end the mission", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  SECTION("one missed tick") {
    SimOptions o = options(43);
    o.max_time_s = 3.0;
    o.step_timeout_s = 0.2;
    PlayerConfig cfg;
    cfg.skip_ticks = {10};
    Run run(43, s, o, cfg);
    INFO(run.outcome.error << run.player.error);
    REQUIRE(run.outcome.result);
    CHECK(run.outcome.dds.step_timeouts == 1);
    CHECK(run.outcome.dds.commands == 29);
    CHECK(run.outcome.result->end_reason == "time limit");
    CHECK(run.outcome.result->samples.size() == 31);
    // Tick 10 flew tick 9's command: same rates.
    const auto& smp = run.outcome.result->samples;
    CHECK(smp[11].state.v_mps == Approx(smp[10].state.v_mps).margin(1.01));
  }
  SECTION("three in a row") {
    SimOptions o = options(44);
    o.max_time_s = 10.0;
    o.step_timeout_s = 0.2;
    PlayerConfig cfg;
    cfg.skip_ticks = {10, 11, 12};
    Run run(44, s, o, cfg);
    REQUIRE(run.outcome.result);
    CHECK(run.outcome.exit_code == 1);
    CHECK(run.outcome.error == "executive not responding");
    CHECK(run.outcome.result->end_reason == "executive not responding");
    CHECK(run.outcome.dds.step_timeouts == 3);
    CHECK(run.outcome.result->samples.size() == 13);  // take-off + ticks 0..11 flown
    REQUIRE(run.player.done());
    CHECK(run.player.clocks.back().state == hexnav_msg_SIM_FINISHED);
  }
}

TEST_CASE("a mission the planner rejects ends with exit status 2 and the planner's reason", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  PlayerConfig cfg;
  cfg.reject = true;
  SimOptions o = options(45);
  o.start_timeout_s = 20.0;
  Run run(45, s, o, cfg);
  CHECK(run.outcome.exit_code == 2);
  CHECK_FALSE(run.outcome.result);
  CHECK_THAT(run.outcome.error, Catch::Contains("mission 1045 rejected by the mission planner: the test planner says no"));
  CHECK(run.player.clocks.empty());  // the clock never started
}

TEST_CASE("the field form carries the mission, and real time flies on the simulator deadlines", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  SECTION("field form, lockstep") {
    SimOptions o = options(46);
    o.max_time_s = 20.0;
    Run run(46, s, o);
    INFO(run.outcome.error << run.player.error);
    REQUIRE(run.outcome.result);
    CHECK(run.player.mission_name == "u-trap-20");  // the scenario's name: and its file, as fields
    CHECK(run.player.mission_source == s.source);
    check_same_flight(*run.outcome.result, fly_reference(s, 20.0));
  }
  SECTION("real time at 50x") {
    SimOptions o = options(49);
    o.mode = ClockMode::realtime;
    o.speed = 50.0;
    o.max_time_s = 10.0;
    const auto w0 = std::chrono::steady_clock::now();
    Run run(49, s, o);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    INFO(run.outcome.error << run.player.error);
    REQUIRE(run.outcome.result);
    const hil::DdsStats& d = run.outcome.dds;
    CHECK(d.mode == ClockMode::realtime);
    CHECK(d.ticks == 100);  // ticks 0..99, each period flown at the next release
    CHECK(run.outcome.result->samples.size() == 101);
    CHECK(run.outcome.result->total_time_s == Approx(10.0));
    CHECK(d.jitter_us.count == 100);
    CHECK(d.latency_us.count == 0);
    CHECK(wall_s >= 0.19);  // 100 periods of 2 ms at least
    REQUIRE(run.player.done());
    CHECK(run.player.clocks.front().mode == hexnav_msg_CLOCK_MODE_REALTIME);
    CHECK(run.player.clocks.front().speed == 50.0);
    // Real time waits for nothing: how many of the player's commands land in the flight's 0.2 s of
    // wall time is the machine's (2 of 100 under ctest -j3 beside other builds, where this case
    // asserted at least 50 and failed). What holds whatever the load: the simulator flew only
    // commands the player wrote, each new one once, and the vehicle held at rest until the first.
    CHECK(d.commands <= static_cast<long>(run.player.answered.size()));
    const auto& samples = run.outcome.result->samples;
    for (std::size_t i = 1; i < samples.size() && samples[i].mode == executive::Mode::idle; ++i) {
      INFO("sample " << i << " before the first command");
      CHECK(samples[i].state.v_mps == 0.0);
    }
  }
}
