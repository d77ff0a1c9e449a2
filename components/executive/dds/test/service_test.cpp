// hexnav-executive's service over DDS: a test participant (peer.hpp) plays the simulator and the
// planner on the service's own in-process domain (ids 20..27 here, one per case; real time:
// service_realtime_test.cpp).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <numbers>

#include "hexnav/executive/adapter/seq_restart.hpp"
#include "hexnav/executive/wire/modes.hpp"
#include "service_fixtures.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::test;
using namespace std::chrono_literals;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST_CASE("lockstep: every SimClock tick gets one command, equal to a directly driven Executive's", "[executive][dds][lockstep]") {
  Flying f(20);
  const ExecutiveConfig cfg = mission_config();
  Executive ref(f.world.scenario.map, cfg);
  REQUIRE(ref.set_path(f.world.path).ok());
  LockstepSim sim(f.peer, 1, cfg.limits, f.world.start_state());
  const Vec2 popup_center = f.world.scenario.map.grid().center({3, 2});
  int following = 0, avoiding = 0;
  for (std::uint64_t k = 0; k < 400; ++k) {
    if (k == 150) {  // a pop-up near the first leg, before the tick's state (the simulator's order)
      f.peer.send_threat(5, popup_center, 400.0);
      ref.report_popup(5, popup_center, 400.0);
    }
    const VehicleState before = sim.vehicle.state();
    const hexnav_msg_VelocityCommand cmd = sim.step();
    ExecutiveInputs in;
    in.now_s = static_cast<double>(k) * 0.1;
    in.has_state = true;
    in.state = before;
    in.state_stamp_s = in.now_s;
    const ExecutiveOutput& out = ref.step(in);
    INFO("tick " << k);
    REQUIRE(cmd.tick == k);
    REQUIRE(cmd.state_seq == k + 1);
    REQUIRE(cmd.v_mps == out.command.v_mps);  // bit for bit
    REQUIRE(cmd.omega_radps == out.command.omega_radps);
    REQUIRE(cmd.mode == adapter::to_msg(out.mode));
    REQUIRE(cmd.subpath == out.subpath);
    REQUIRE(cmd.plan_id == 1);
    REQUIRE(cmd.replan_request_id == 0);
    REQUIRE(cmd.fallback == (out.idwa_ran && out.idwa.fallback));
    REQUIRE(cmd.stamp_ns == static_cast<std::int64_t>(k) * kPeriodNs);
    REQUIRE(cmd.seq == k + 1);
    following += out.mode == Mode::following;
    avoiding += out.mode == Mode::avoiding;
  }
  CHECK(following > 100);
  CHECK(avoiding > 10);
  // Exactly one per tick: the service wrote 400 commands (its telemetry, published after each
  // tick), and those are the 400 the peer took, one per tick.
  REQUIRE(eventually([&] { return f.service.telemetry().ticks >= 400; }));
  CHECK(f.service.telemetry().commands == 400);
  CHECK(f.peer.drain_commands() == 0);
  CHECK(f.peer.commands_seen() == 400);
  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.cycle.cycles >= 400; });
  CHECK(st.loop == hexnav_msg_LOOP_LOCKSTEP);
  CHECK(st.sync_timeouts == 0);
  CHECK(st.known_threats == 1);
  CHECK(st.rejected_states + st.rejected_paths + st.rejected_threats + st.rejected_missions == 0);
  CHECK(st.cycle.p50_us > 0.0F);
  CHECK(st.cycle.max_us >= st.cycle.p99_us);
  CHECK(st.window_ticks == 100);
  CHECK(st.period_s == 0.1F);
}

TEST_CASE("a late-started executive gets the durable mission and path and flies", "[executive][dds][late-join]") {
  dds::Domain domain(21, dds::loopback_config_xml());
  Peer peer(21);
  OpenWorld w;
  peer.send_mission(1, w.scenario);
  peer.send_path(1, 1, w.path);
  // Both are in the writers' (transient-local) histories once write() returned: the executive
  // joins after them.
  ExecutiveService service(test_options(21));
  service.start();
  peer.wait_for_executive();
  REQUIRE(peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 1 && s.plan_id == 1; }));
  LockstepSim sim(peer, 1, mission_config().limits, w.start_state());
  hexnav_msg_VelocityCommand cmd{};
  for (int k = 0; k < 30; ++k) cmd = sim.step();
  CHECK(cmd.mode == hexnav_msg_MODE_FOLLOWING);
  CHECK(cmd.plan_id == 1);
  CHECK(cmd.v_mps > 0.0);
}

TEST_CASE("a path that arrives before its mission is kept and flown once the mission is in", "[executive][dds][late-join]") {
  dds::Domain domain(22, dds::loopback_config_xml());
  ExecutiveService service(test_options(22));
  service.start();
  Peer peer(22);
  peer.wait_for_executive();
  OpenWorld w;
  peer.send_path(1, 1, w.path);
  REQUIRE(peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 0; }));
  // Taken by the loop (and kept: no mission to fly it yet) before the mission is sent.
  REQUIRE(eventually([&] { return service.telemetry().taken.paths >= 1; }));
  CHECK(service.telemetry().mission_id == 0);
  CHECK(service.telemetry().plan_id == 0);
  peer.send_mission(1, w.scenario);
  const auto ready = peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 1 && s.plan_id == 1; });
  REQUIRE(ready);
  CHECK(ready->rejected_paths == 0);
}

TEST_CASE("withheld states: holding state_stale within state_timeout_s + 1 tick, following again when they return",
          "[executive][dds][stale]") {
  Flying f(23);
  LockstepSim sim(f.peer, 1, mission_config().limits, f.world.start_state());
  for (int k = 0; k < 30; ++k) REQUIRE(sim.step().mode == hexnav_msg_MODE_FOLLOWING);
  const std::uint64_t last_with_state = sim.tick - 1;  // its state is stamped last_with_state * 0.1 s
  std::uint64_t first_hold = 0;
  for (int k = 0; k < 20; ++k) {
    const auto cmd = sim.step(true);
    INFO("tick " << cmd.tick);
    if (cmd.mode == hexnav_msg_MODE_HOLDING) {
      if (first_hold == 0) first_hold = cmd.tick;
      CHECK(cmd.state_seq == 0);  // a blind hold answers no state
    } else {
      CHECK(first_hold == 0);  // once holding, it stays holding while states are withheld
      CHECK(cmd.state_seq == sim.seq);  // flying on the last state while it is fresh
    }
  }
  // Stale when now - stamp > 0.35 s: the fourth tick without a state (0.4 s), within
  // state_timeout_s / dt + 1 ticks of the last one.
  CHECK(first_hold == last_with_state + 4);
  CHECK(first_hold <= last_with_state + static_cast<std::uint64_t>(std::ceil(0.35 / 0.1)) + 1);
  const auto held = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.mode == hexnav_msg_MODE_HOLDING; });
  CHECK(held.reason == hexnav_msg_HOLD_STATE_STALE);
  CHECK(held.stale_ticks >= 1);
  // States return: the very next tick flies on it.
  const auto back = sim.step();
  CHECK(back.mode == hexnav_msg_MODE_FOLLOWING);
  CHECK(back.state_seq == sim.seq);
  for (int k = 0; k < 10; ++k) CHECK(sim.step().mode == hexnav_msg_MODE_FOLLOWING);
  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.mode == hexnav_msg_MODE_FOLLOWING; });
  CHECK(st.stale_ticks == 20 - 3);
  CHECK(st.sync_timeouts == 0);
}

TEST_CASE("NaN, inf, out-of-range and stale-seq states are rejected and counted while the loop goes on", "[executive][dds][bad-input]") {
  Flying f(24);
  const VehicleLimits lim = mission_config().limits;
  LockstepSim sim(f.peer, 1, lim, f.world.start_state());
  for (int k = 0; k < 10; ++k) sim.step();
  struct Bad {
    const char* name;
    void (*mutate)(hexnav_msg_VehicleState&);
    const char* field;
  };
  const Bad bad[] = {
      {"NaN x", [](hexnav_msg_VehicleState& m) { m.x_m = kNaN; }, ".x_m: not finite"},
      {"inf y", [](hexnav_msg_VehicleState& m) { m.y_m = INFINITY; }, ".y_m: not finite"},
      {"inf v", [](hexnav_msg_VehicleState& m) { m.v_mps = -INFINITY; }, ".v_mps: not finite"},
      {"NaN omega", [](hexnav_msg_VehicleState& m) { m.omega_radps = kNaN; }, ".omega_radps: not finite"},
      {"negative v", [](hexnav_msg_VehicleState& m) { m.v_mps = -1.0; }, ".v_mps: must be in"},
      {"v > 2 v_max", [](hexnav_msg_VehicleState& m) { m.v_mps = 101.0; }, ".v_mps: must be in"},
      {"omega > 2 omega_max", [](hexnav_msg_VehicleState& m) { m.omega_radps = 1.0; }, ".omega_radps: must be within"},
      {"heading out of (-pi, pi]", [](hexnav_msg_VehicleState& m) { m.heading_rad = 4.0; }, ".heading_rad: must be in"},
      {"20 km outside the map", [](hexnav_msg_VehicleState& m) { m.x_m = -20'000.0; }, ".x_m: more than 10 km outside"},
      {"stale seq", [](hexnav_msg_VehicleState& m) { m.seq = 3; }, ".seq: not above the last accepted"},
  };
  std::uint64_t rejected = 0;
  for (const Bad& b : bad) {
    INFO(b.name);
    // This tick's state is bad: the executive flies on (the last good one is still fresh).
    const VehicleState& v = sim.vehicle.state();
    hexnav_msg_VehicleState m{};
    m.vehicle_id = 1;
    m.seq = ++sim.seq;
    m.stamp_ns = static_cast<std::int64_t>(sim.tick) * kPeriodNs;
    m.x_m = v.position_m.x;
    m.y_m = v.position_m.y;
    m.heading_rad = v.heading_rad;
    m.v_mps = v.v_mps;
    m.omega_radps = v.omega_radps;
    b.mutate(m);
    f.peer.send_raw_state(m);
    f.peer.send_clock(sim.tick, 1, m.seq);
    const auto cmd = f.peer.wait_command(sim.tick);
    REQUIRE(cmd);
    CHECK(cmd->mode == hexnav_msg_MODE_FOLLOWING);
    CHECK(std::isfinite(cmd->v_mps));
    sim.vehicle.step({cmd->v_mps, cmd->omega_radps}, 0.1);
    ++sim.tick;
    ++rejected;
    const auto st = f.status_when([&](const hexnav_msg_ExecutiveStatus& s) { return s.rejected_states == rejected; });
    CHECK_THAT(std::string(st.last_error), Catch::StartsWith("vehicle_state(vehicle 1, seq ") && Catch::Contains(b.field));
    // A good state between bad ones keeps the previous state fresh and the seq numbering going.
    sim.step();
  }
  // The state stream restarts its numbering (a rebooted autopilot): stale seqs are rejected
  // until kSeqRestartSamples in a row, each above the one before, make it a new stream.
  std::uint64_t restarted_seq = 0;
  for (int i = 1; i <= adapter::SeqRestartDetector::kSamples; ++i) {
    f.peer.send_state(static_cast<std::uint64_t>(i), static_cast<std::int64_t>(sim.tick) * kPeriodNs, sim.vehicle.state());
    f.peer.send_clock(sim.tick, 1, static_cast<std::uint64_t>(i));
    const auto c = f.peer.wait_command(sim.tick);
    REQUIRE(c);
    sim.vehicle.step({c->v_mps, c->omega_radps}, 0.1);
    ++sim.tick;
    if (i < adapter::SeqRestartDetector::kSamples) ++rejected;
    restarted_seq = c->state_seq;
    if (i <= 3) CHECK(c->mode == hexnav_msg_MODE_FOLLOWING);  // on the last good state while it is fresh
  }
  CHECK(restarted_seq == static_cast<std::uint64_t>(adapter::SeqRestartDetector::kSamples));
  sim.seq = adapter::SeqRestartDetector::kSamples;
  // Another vehicle's state in the clock (a lockstep fleet's others, SimClock.sky) is not this
  // vehicle's state: a bad one is rejected and counted by the same rule, naming that vehicle,
  // and this vehicle flies on. Its sample on the state topic is not used in lockstep.
  hexnav_msg_VehicleState other{};
  other.vehicle_id = 2;
  other.seq = 1;
  other.x_m = kNaN;
  f.peer.send_raw_state(other);
  VehicleState bad_other;
  bad_other.position_m.x = kNaN;
  f.peer.set_sky({Peer::sky_vehicle(2, 1, static_cast<std::int64_t>(sim.tick) * kPeriodNs, bad_other)});
  ++rejected;
  CHECK(sim.step().mode == hexnav_msg_MODE_FOLLOWING);
  f.peer.set_sky({});
  for (int k = 0; k < 9; ++k) CHECK(sim.step().mode == hexnav_msg_MODE_FOLLOWING);
  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.cycle.cycles >= 50; });
  CHECK(st.rejected_states == rejected);
  CHECK_THAT(std::string(st.last_error), Catch::StartsWith("vehicle_state(vehicle 2, seq 1).x_m: not finite"));
  CHECK(st.mode == hexnav_msg_MODE_FOLLOWING);
  CHECK(st.sync_timeouts == 0);
}

TEST_CASE("bad paths, threats and missions are rejected and counted while the previous mission keeps flying",
          "[executive][dds][bad-input]") {
  Flying f(25);
  LockstepSim sim(f.peer, 1, mission_config().limits, f.world.start_state());
  for (int k = 0; k < 5; ++k) sim.step();
  const auto rejected_after = [&](const char* what, auto count, const char* text) {
    INFO(what);
    const auto st = f.status_when([&](const hexnav_msg_ExecutiveStatus& s) { return count(s); });
    CHECK_THAT(std::string(st.last_error), Catch::Contains(text));
    for (int k = 0; k < 3; ++k) CHECK(sim.step().mode == hexnav_msg_MODE_FOLLOWING);  // flies on
    CHECK(st.mission_id == 1);
    CHECK(st.plan_id == 1);
  };

  // Paths: a NaN key node, none at all, an unknown status (all for this mission, newer plans).
  std::vector<Vec2> nan_path = f.world.path;
  nan_path[1].y = kNaN;
  f.peer.send_path(1, 2, nan_path);
  rejected_after("NaN key node", [](const auto& s) { return s.rejected_paths == 1; }, "global_path(vehicle 1, mission 1, plan 2).key_nodes_m[1]: not finite");
  f.peer.send_path(1, 3, std::span<const Vec2>{});
  rejected_after("no key nodes", [](const auto& s) { return s.rejected_paths == 2; }, "plan 3).key_nodes_m: must hold 1..max_key_nodes");
  // (An unknown status cannot be sent: Cyclone refuses to write an enum value outside the IDL's,
  // so that check, conversions_test.cpp, is defence in depth.)
  std::vector<Vec2> far_path = f.world.path;
  far_path[2].x = INFINITY;
  f.peer.send_path(1, 4, far_path);
  rejected_after("inf key node", [](const auto& s) { return s.rejected_paths == 3; }, "plan 4).key_nodes_m[2]: not finite (got inf)");
  // An old plan again (a planner answering after a restart) changes nothing and is no fault.
  f.peer.send_path(1, 1, f.world.path);
  f.peer.set_plan_id(1);

  // Threats: a NaN radius, a negative id, an infinite centre.
  const auto threat = [&](std::int32_t id, double x, double r) {
    hexnav_msg_ThreatReport t{};
    t.source_id = 1;
    t.threat_id = id;
    t.center_m = {x, 0.0};
    t.radius_m = r;
    f.peer.send_raw_threat(t);
  };
  threat(3, 0.0, kNaN);
  rejected_after("NaN radius", [](const auto& s) { return s.rejected_threats == 1; }, "threat_report(source 1, threat 3).radius_m: must be finite");
  threat(-4, 0.0, 300.0);
  rejected_after("negative id", [](const auto& s) { return s.rejected_threats == 2; }, "threat_report(source 1, threat -4).threat_id: must be >= 0");
  threat(6, INFINITY, 300.0);
  rejected_after("inf centre", [](const auto& s) { return s.rejected_threats == 3; }, "threat_report(source 1, threat 6).center_m.x_m: not finite");

  // Missions: a start off the grid, an unknown uav override, a bad grid size.
  Scenario off = f.world.scenario;
  off.start = {40, 2};
  f.peer.send_mission(2, off);
  rejected_after("start off the grid", [](const auto& s) { return s.rejected_missions == 1; }, "mission_request(vehicle 1, mission 2).start");
  Scenario bad_uav = f.world.scenario;
  bad_uav.uav.push_back({"warp_factor", 9.0, 0});
  f.peer.send_mission(3, bad_uav);
  rejected_after("unknown uav key", [](const auto& s) { return s.rejected_missions == 2; }, "unknown uav parameter 'warp_factor'");
  f.peer.send_mission_edited(4, f.world.scenario, [](hexnav_msg_MissionRequest& r) { r.rows = 1; });
  rejected_after("bad grid size", [](const auto& s) { return s.rejected_missions == 3; }, "mission_request(vehicle 1, mission 4).rows: must be in 2..4096, got 1");

  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.cycle.cycles >= 30; });
  CHECK(st.rejected_paths == 3);
  CHECK(st.rejected_threats == 3);
  CHECK(st.rejected_missions == 3);
  CHECK(st.rejected_states == 0);
  CHECK(st.known_threats == 0);
  CHECK(st.mode == hexnav_msg_MODE_FOLLOWING);
}

TEST_CASE("replan: a threat on the next key node asks for plan 2, which is flown, and PLAN_NO_PATH then holds no_path",
          "[executive][dds][replan]") {
  Flying f(26);
  const ExecutiveConfig cfg = mission_config();
  LockstepSim sim(f.peer, 1, cfg.limits, f.world.start_state());
  for (int k = 0; k < 20; ++k) REQUIRE(sim.step().mode == hexnav_msg_MODE_FOLLOWING);

  // A pop-up covering key node 1.
  f.peer.send_threat(7, f.world.path[1] + Vec2{150.0, 0.0}, 600.0);
  const VehicleState at_request = sim.vehicle.state();
  const auto cmd = sim.step();
  CHECK(cmd.mode == hexnav_msg_MODE_HOLDING);
  REQUIRE(cmd.replan_request_id == 1);
  const auto req = f.peer.wait_replan(1);
  REQUIRE(req);
  CHECK(req->vehicle_id == 1);
  CHECK(req->mission_id == 1);
  CHECK(req->reason == hexnav_msg_REPLAN_KEY_NODE_COVERED);
  CHECK(req->from_m.x_m == at_request.position_m.x);
  CHECK(req->from_m.y_m == at_request.position_m.y);
  CHECK(req->inflation_m == cfg.idwa.safety_radius_m);
  CHECK(req->stamp_ns == static_cast<std::int64_t>(cmd.tick) * kPeriodNs);
  REQUIRE(f.peer.last_avoid().size() == 1);
  CHECK(f.peer.last_avoid()[0].threat_id == 7);
  CHECK(f.peer.last_avoid()[0].radius_m == 600.0);
  CHECK(f.peer.last_avoid()[0].center_m.x_m == f.world.path[1].x + 150.0);
  const auto holding = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.mode == hexnav_msg_MODE_HOLDING; });
  CHECK(holding.reason == hexnav_msg_HOLD_REPLAN_PENDING);
  CHECK(holding.replans == 1);

  // The planner's answer: plan 1 + request id, around the pop-up.
  const Grid& g = f.world.scenario.map.grid();
  const std::vector<Vec2> around{at_request.position_m, g.center({5, 3}), g.center({8, 8})};
  f.peer.send_path(1, 2, around);
  const auto flown = sim.step();
  CHECK(flown.plan_id == 2);
  CHECK((flown.mode == hexnav_msg_MODE_FOLLOWING || flown.mode == hexnav_msg_MODE_AVOIDING));
  for (int k = 0; k < 10; ++k) {
    const auto c = sim.step();
    CHECK(c.plan_id == 2);
    CHECK(c.replan_request_id == 1);
  }
  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.plan_id == 2; });
  CHECK(st.known_threats == 1);

  // A second pop-up on the new path's next key node: request 2, answered PLAN_NO_PATH (plan 3).
  f.peer.send_threat(8, g.center({5, 3}), 500.0);
  const auto second = sim.step();
  REQUIRE(second.replan_request_id == 2);
  const auto req2 = f.peer.wait_replan(2);
  REQUIRE(req2);
  CHECK(f.peer.last_avoid().size() == 2);
  f.peer.send_path(1, 3, std::span<const Vec2>{}, hexnav_msg_PLAN_NO_PATH, "a pop-up covers the goal");
  for (int k = 0; k < 5; ++k) CHECK(sim.step().mode == hexnav_msg_MODE_HOLDING);
  const auto no_path = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.reason == hexnav_msg_HOLD_NO_PATH; });
  CHECK(no_path.mode == hexnav_msg_MODE_HOLDING);
  CHECK(no_path.plan_id == 2);  // still the last path it had
  CHECK(no_path.rejected_paths == 0);
  // Disposing a pop-up withdraws it.
  f.peer.dispose_threat(8);
  sim.step();
  CHECK(f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.known_threats == 1; }).known_threats == 1);
}

TEST_CASE("a new mission replaces the current one at a tick boundary and the old one's paths are ignored", "[executive][dds][mission]") {
  Flying f(27);
  LockstepSim sim(f.peer, 1, mission_config().limits, f.world.start_state());
  for (int k = 0; k < 10; ++k) sim.step();
  OpenWorld w2;
  w2.scenario.uav.push_back({"v_max_mps", 30.0, 0});
  f.peer.send_mission(2, w2.scenario);
  f.peer.send_path(2, 1, w2.path);
  REQUIRE(f.peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 2 && s.plan_id == 1; }));
  // A late answer for mission 1 is not this mission's.
  f.peer.send_path(1, 2, f.world.path);
  LockstepSim sim2(f.peer, 2, mission_config().limits, w2.start_state());
  f.peer.set_plan_id(1);
  double vmax = 0.0;
  for (int k = 0; k < 100; ++k) {
    const auto c = sim2.step();
    CHECK(c.plan_id == 1);
    vmax = std::max(vmax, c.v_mps);
  }
  CHECK(vmax <= 30.0);  // the new mission's uav override
  CHECK(vmax > 25.0);
  const auto st = f.status_when([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 2 && s.cycle.cycles >= 110; });
  CHECK(st.rejected_paths == 0);
  CHECK(st.rejected_missions == 0);
}

// docs/security.md#vehicles-are-separated: secured, this vehicle's states are read in its own
// partition v1 by a reader of their own, so another vehicle's key writing a state keyed vehicle 1
// (its writer in v2) between the real state and the tick never displaces the real one from the
// keep-last history: every tick is answered on the real state and no tick waits for a lost
// state. In lockstep the executive's one state reader is in v1 alone (the fleet's others come in
// its clock), so the forgeries never reach it: none is there to reject.
TEST_CASE("secured: a forged state of this vehicle written after the real one never displaces it", "[executive][dds][security]") {
  const TestCredentials& c = test_credentials();
  dds::use_credentials(c.executive);
  struct Plain {
    ~Plain() { dds::use_credentials(std::nullopt); }
  } plain_after;
  const dds_domainid_t id = 58;
  dds::Domain domain(id, dds::loopback_config_xml());
  ExecutiveService service(test_options(id, LoopKind::lockstep));
  service.start();
  PeerCredentials pc;
  pc.sim = &c.executive;
  pc.planner = &c.executive;
  Peer peer(id, 1, &pc);
  peer.wait_for_executive();
  OpenWorld w;
  peer.send_mission(1, w.scenario);
  peer.send_path(1, 1, w.path);
  REQUIRE(peer.wait_status([](const hexnav_msg_ExecutiveStatus& s) { return s.mission_id == 1 && s.plan_id == 1; }));
  VehicleModel vehicle(mission_config().limits, w.start_state());
  std::uint64_t seq = 0;
  constexpr std::uint64_t kTicks = 30;
  for (std::uint64_t tick = 0; tick < kTicks; ++tick) {
    const std::int64_t stamp = static_cast<std::int64_t>(tick) * kPeriodNs;
    peer.send_state(++seq, stamp, vehicle.state());
    hexnav_msg_VehicleState forged{};
    forged.vehicle_id = 1;
    forged.seq = seq + 1'000'000;  // issue 21: the real ones would be stale after it
    forged.stamp_ns = stamp;
    forged.x_m = vehicle.state().position_m.x + 500.0;
    forged.y_m = vehicle.state().position_m.y;
    peer.send_state_from(2, forged);
    peer.send_clock(tick, 1, seq);
    const auto cmd = peer.wait_command(tick);
    REQUIRE(cmd.has_value());
    CHECK(cmd->state_seq == seq);  // answered on the real state
    vehicle.step({cmd->v_mps, cmd->omega_radps}, 0.1);
  }
  const auto st = peer.wait_status([&](const hexnav_msg_ExecutiveStatus& s) { return s.cycle.cycles >= kTicks; });
  REQUIRE(st.has_value());
  CHECK(st->rejected_states == 0);
  CHECK(st->sync_timeouts == 0);
  CHECK(st->stale_ticks == 0);
  service.stop();
  service.join();
}
