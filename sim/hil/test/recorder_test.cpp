// The shared pieces of the closed loop (hexnav_flight's recorder.hpp): PopupSchedule,
// FlightRecorder and the end rules, and fly() built on them giving the record the loop gave
// before they were factored out (a copy of that loop is the reference here).
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "library.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/common/threat_field.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/flight/recorder.hpp"

using namespace hexnav;
using namespace hexnav::flight;
using executive::Mode;
using executive::Reason;

namespace {

using hexnav::test::load;

FlightOptions options_for(const Scenario& s) {
  FlightOptions o;
  o.exec = *executive::ExecutiveConfig::from_overrides(s.uav, s.source);
  return o;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// fly() as it was before the recorder existed (sim/flight/src/flight.cpp at that time), kept
// verbatim as the reference the refactored fly() must reproduce.
FlightResult reference_fly(const Scenario& scenario, const FlightOptions& options, const Planner& planner) {
  const Map& map = scenario.map;
  const Grid& grid = map.grid();
  const CostModel model = scenario.cost_model();
  FlightResult r;
  const Plan plan = planner(map, model, scenario.start, scenario.goal, options.seed);
  REQUIRE_FALSE(plan.cells.empty());
  r.global_path = plan.cells;
  r.key_nodes = key_nodes(grid, plan.cells);
  r.plan_metrics = path_metrics(map, model, plan.cells);
  r.plan_ms = plan.runtime_ms;
  r.plan_gap_pct = plan.gap_pct();
  r.plan_flown = plan.flown;
  r.plan_flown_why = plan.flown_why;
  r.plan_optimum_turns = plan.optimum_turns;
  executive::ExecutiveConfig ec = options.exec;
  ec.popup_capacity = std::max(ec.popup_capacity, static_cast<int>(scenario.popups.size()));
  const double dt = ec.idwa.control_period_s;
  const double inflation = options.popup_inflation_m >= 0 ? options.popup_inflation_m : ec.idwa.safety_radius_m;
  const double max_time = options.max_time_s > 0 ? options.max_time_s
                                                 : 4.0 * r.plan_metrics.cost.length_km * 1000.0 / ec.limits.v_max_mps +
                                                       (ec.max_replans + 1) * ec.block_timeout_s + 120.0;
  executive::Executive exec(map, ec);
  ThreatField truth(map, std::max<int>(1, static_cast<int>(scenario.popups.size())));
  std::vector<Vec2> nodes = path_points(grid, r.key_nodes);
  REQUIRE(exec.set_path(nodes).ok());
  VehicleState init;
  init.position_m = grid.center(scenario.start);
  if (nodes.size() > 1) {
    const Vec2 d = nodes[1] - nodes[0];
    init.heading_rad = std::atan2(d.y, d.x);
  }
  VehicleModel vehicle(ec.limits, init);
  for (const Popup& p : scenario.popups) r.popups.push_back({p.name, p.appear_s, -1.0, false, {}, false, 0.0, 0.0});
  std::vector<bool> appeared(scenario.popups.size(), false);
  const auto steps = static_cast<long>(std::ceil(max_time / dt));
  Sample s0;
  s0.state = init;
  s0.clearance_m = truth.nearest(init.position_m).distance_m;
  r.samples.push_back(s0);
  std::vector<double> cycle_us;
  std::vector<double> subpath_end{0.0};
  double terminal_hold_since = -1.0;
  r.min_clearance_m = r.min_terrain_clearance_m = r.min_popup_clearance_m = kInf;
  r.end_reason = "time limit";
  int last_subpath = 0;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const VehicleState& now = vehicle.state();
    for (std::size_t i = 0; i < scenario.popups.size(); ++i) {
      const Popup& p = scenario.popups[i];
      if (appeared[i] || t + 1e-9 < p.appear_s) continue;
      if (options.popup_guard_m > 0 && distance(now.position_m, p.center_m) < p.radius_m + options.popup_guard_m) {
        r.popups[i].deferred = true;
        continue;
      }
      appeared[i] = true;
      r.popups[i].appeared_s = t;
      r.popups[i].vehicle_m = now.position_m;
      truth.set_popup(static_cast<int>(i), p.center_m, p.radius_m);
      exec.report_popup(static_cast<std::int32_t>(i), p.center_m, p.radius_m);
    }
    executive::ExecutiveInputs in;
    in.now_s = t;
    in.has_state = true;
    in.state = now;
    in.state_stamp_s = t;
    const executive::ExecutiveOutput& out = exec.step(in);
    cycle_us.push_back(0.0);
    if (out.replan_requested) {
      r.replan_events.push_back(answer_replan(exec, map, model, scenario.goal, inflation, planner,
                                              options.seed + static_cast<std::uint64_t>(exec.replans()), t));
    }
    if (out.mode == Mode::arrived || out.mode == Mode::aborted) {
      while (last_subpath < out.subpath) {
        subpath_end.push_back(t);
        ++last_subpath;
      }
      r.reached = out.mode == Mode::arrived;
      r.end_reason = r.reached ? "arrived" : "aborted";
      break;
    }
    const Vec2 before = vehicle.state().position_m;
    vehicle.step(out.command, dt);
    const VehicleState& after = vehicle.state();
    Sample smp;
    smp.t_s = t + dt;
    smp.state = after;
    smp.subpath = out.subpath;
    smp.mode = out.mode;
    smp.reason = out.reason;
    smp.fallback = out.idwa.fallback;
    const Proximity terrain = truth.nearest_along(before, after.position_m, kInf, kMaskTerrain);
    const Proximity popup = truth.nearest_along(before, after.position_m, kInf, kMaskPopups);
    smp.clearance_m = std::min(terrain.distance_m, popup.distance_m);
    smp.violation = terrain.contact || popup.contact;
    r.min_terrain_clearance_m = std::min(r.min_terrain_clearance_m, terrain.distance_m);
    if (popup.kind == ThreatKind::popup) r.min_popup_clearance_m = std::min(r.min_popup_clearance_m, popup.distance_m);
    r.min_clearance_m = std::min(r.min_clearance_m, smp.clearance_m);
    if (smp.violation) ++r.violations;
    r.samples.push_back(smp);
    while (last_subpath < out.subpath) {
      subpath_end.push_back(t);
      ++last_subpath;
    }
    const bool terminal_hold = out.mode == Mode::holding && (out.reason == Reason::no_path || out.reason == Reason::replan_limit);
    if (terminal_hold) {
      if (terminal_hold_since < 0) terminal_hold_since = t;
      if (t - terminal_hold_since >= options.hold_settle_s) {
        r.end_reason = std::string("holding: ") + executive::to_string(out.reason);
        if (!r.replan_events.empty() && !r.replan_events.back().ok) r.end_reason += " (" + r.replan_events.back().message + ")";
        break;
      }
    } else {
      terminal_hold_since = -1.0;
    }
  }
  r.end_mode = exec.last().mode;
  r.total_time_s = r.samples.back().t_s;
  for (std::size_t i = 1; i < subpath_end.size(); ++i) r.subpath_times_s.push_back(subpath_end[i] - subpath_end[i - 1]);
  std::vector<Vec2> pts;
  for (const Sample& s : r.samples) pts.push_back(s.state.position_m);
  r.cost = model.polyline(pts);
  r.replans = exec.replans();
  r.cycle = cycle_stats(std::move(cycle_us), dt);
  r.limits = ec.limits;
  r.idwa = exec.idwa().counters();
  r.exec = exec.counters();
  r.vehicle_clamps = vehicle.clamped_commands();
  return r;
}

// summary.json without the wall-clock fields.
nlohmann::json summary_without_times(const Scenario& s, const FlightResult& r) {
  auto j = nlohmann::json::parse(summary_json(s, r, 1));
  j.erase("wall_ms");
  j.erase("cycle_time_us");
  j["plan"].erase("runtime_ms");
  return j;
}

void check_same_record(const Scenario& s, const FlightResult& a, const FlightResult& b) {
  CHECK(trajectory_csv(a) == trajectory_csv(b));
  CHECK(summary_without_times(s, a) == summary_without_times(s, b));
  REQUIRE(a.samples.size() == b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    INFO("sample " << i);
    CHECK(a.samples[i].reason == b.samples[i].reason);
    CHECK(a.samples[i].violation == b.samples[i].violation);
    CHECK(a.samples[i].fallback == b.samples[i].fallback);
  }
  REQUIRE(a.popups.size() == b.popups.size());
  for (std::size_t i = 0; i < a.popups.size(); ++i) {
    CHECK(a.popups[i].vehicle_m.x == b.popups[i].vehicle_m.x);
    CHECK(a.popups[i].vehicle_m.y == b.popups[i].vehicle_m.y);
  }
  CHECK(a.cycle.cycles == b.cycle.cycles);
  CHECK(a.idwa.cycles == b.idwa.cycles);
  CHECK(a.idwa.candidates == b.idwa.candidates);
  CHECK(a.exec.ticks == b.exec.ticks);
  CHECK(a.vehicle_clamps == b.vehicle_clamps);
}

}  // namespace

TEST_CASE("PopupSchedule: a pop-up appears at the first tick at or after its time, deferred near the vehicle", "[hil][recorder]") {
  const std::vector<Popup> popups{{"far", {10000, 0}, 500, 0.25}, {"near", {0, 0}, 200, 0.0}};
  PopupSchedule sched(popups, 300.0);
  std::vector<int> seen;
  const auto tick = [&](double t, Vec2 at) { sched.due(t, at, [&](int i, const Popup&) { seen.push_back(i); }); };
  tick(0.0, {0, 0});  // "near" is due but the vehicle is on it
  CHECK(seen.empty());
  CHECK(sched.events()[1].deferred);
  tick(0.2, {100, 0});
  CHECK(seen.empty());  // "far" not yet due (0.25 s)
  tick(0.3, {499, 0});  // "far" due, the vehicle 9501 m away; "near" still within 200 + 300 m
  REQUIRE(seen == std::vector<int>{0});
  CHECK(sched.events()[0].appeared_s == 0.3);
  CHECK_FALSE(sched.events()[0].deferred);
  tick(0.4, {500, 0});  // exactly radius + guard away: it appears
  REQUIRE(seen == std::vector<int>{0, 1});
  CHECK(sched.events()[1].appeared_s == 0.4);
  CHECK(sched.events()[1].vehicle_m.x == 500.0);
  tick(0.5, {500, 0});
  CHECK(seen.size() == 2);  // each appears once
  CHECK(sched.appeared(0));
  CHECK(sched.appeared(1));
}

TEST_CASE("FlightRecorder: the end rules, the time limit and the sub-path times", "[hil][recorder]") {
  const Scenario s = load("u-trap-20");
  const FlightOptions o = options_for(s);
  const Plan plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);

  FlightRecorder rec(s, o.exec, 300.0, 1.0);
  rec.set_plan(plan.cells, 12.5);
  const double km = path_metrics(s.map, s.cost_model(), plan.cells).cost.length_km;
  CHECK(rec.time_limit_s(0.0) == Approx(4.0 * km * 1000.0 / o.exec.limits.v_max_mps + (o.exec.max_replans + 1) * o.exec.block_timeout_s + 120.0));
  CHECK(rec.time_limit_s(77.0) == 77.0);
  CHECK(rec.max_ticks(77.0) == 770);
  const VehicleState init = rec.take_off_state();
  CHECK(init.position_m.x == s.map.grid().center(s.start).x);
  const std::vector<Vec2> nodes = rec.key_node_points();
  CHECK(init.heading_rad == std::atan2(nodes[1].y - nodes[0].y, nodes[1].x - nodes[0].x));

  rec.start(init, 100);
  VehicleState st = init;
  const auto fly_period = [&](double t, int subpath, Mode mode, Reason reason) {
    const Vec2 before = st.position_m;
    st.position_m.x += 1.0;
    return rec.flown(t, before, st, {subpath, mode, reason, false, 5.0});
  };
  // Times in quarters of a second: exact in binary, so the 1 s hold is exactly 4 periods.
  CHECK_FALSE(fly_period(0.0, 0, Mode::following, Reason::none));
  CHECK_FALSE(fly_period(0.25, 1, Mode::following, Reason::none));  // sub-path 0 ended at 0.25 s
  // A terminal hold ends the flight after hold_settle_s (1 s here) without a break.
  CHECK_FALSE(fly_period(0.5, 1, Mode::holding, Reason::no_path));
  CHECK_FALSE(fly_period(0.75, 1, Mode::holding, Reason::replan_pending));  // a break: starts over
  double t = 1.0;
  int periods = 0;
  while (!fly_period(t, 1, Mode::holding, Reason::replan_limit)) {
    t += 0.25;
    ++periods;
    REQUIRE(periods < 20);
  }
  CHECK(periods == 4);
  CHECK(rec.record().end_reason == "holding: replan_limit");
  FlightEnd end;
  end.end_mode = Mode::holding;
  end.replans = 3;
  end.wall_start = std::chrono::steady_clock::now();
  const FlightResult r = rec.finish(end);
  CHECK_FALSE(r.reached);
  CHECK(r.samples.size() == 10);
  CHECK(r.total_time_s == Approx(2.0 + o.exec.idwa.control_period_s));
  REQUIRE(r.subpath_times_s.size() == 1);
  CHECK(r.subpath_times_s[0] == 0.25);
  CHECK(r.replans == 3);
  CHECK(r.plan_ms == 12.5);
  CHECK(r.cycle.cycles == 0);  // cycle() was never called

  // arrived: decided() ends it before the vehicle moves again, closing the sub-paths.
  FlightRecorder rec2(s, o.exec, 300.0, 10.0);
  rec2.set_plan(plan.cells, 1.0);
  rec2.start(init, 10);
  CHECK_FALSE(rec2.decided(0.0, Mode::following, 0));
  CHECK(rec2.decided(0.5, Mode::arrived, 2));  // key nodes 1 and 2 reached at once
  const FlightResult r2 = rec2.finish({Mode::arrived, 0, {}, {}, 0, std::chrono::steady_clock::now()});
  CHECK(r2.reached);
  CHECK(r2.end_reason == "arrived");
  CHECK(r2.subpath_times_s == std::vector<double>{0.5, 0.0});
  CHECK(r2.total_time_s == 0.0);
}

TEST_CASE("fly() on the shared recorder gives the record of the loop before it (replan, no path, deferred pop-up)",
          "[hil][recorder]") {
  const Planner planner = exact_planner();
  SECTION("a pop-up on a key node: one replan, reached") {
    Scenario s = load("terrain-20");
    const Grid& g = s.map.grid();
    s.popups = {{"on-key", g.center({15, 5}), 700.0, 100.0}, {"mid", {12000, 16454.5}, 500.0, 300.0}};
    const FlightOptions o = options_for(s);
    const Result<FlightResult> a = fly(s, o, planner);
    REQUIRE(a.ok());
    const FlightResult b = reference_fly(s, o, planner);
    CHECK(a->replans >= 1);
    CHECK(a->reached);
    check_same_record(s, *a, b);
  }
  SECTION("a pop-up on the goal: holding no_path after 10 s") {
    Scenario s = load("terrain-20");
    s.popups = {{"on-goal", s.map.grid().center(s.goal), 700.0, 30.0}};
    const FlightOptions o = options_for(s);
    const Result<FlightResult> a = fly(s, o, planner);
    REQUIRE(a.ok());
    CHECK(a->end_reason == "holding: no_path (a pop-up covers the goal)");
    check_same_record(s, *a, reference_fly(s, o, planner));
  }
  SECTION("a pop-up on the start at t = 0: deferred (the guard on); and a time limit") {
    Scenario s = load("u-trap-20");
    s.popups = {{"on-start", s.map.grid().center(s.start), 200.0, 0.0}};
    FlightOptions o = options_for(s);
    o.popup_guard_m = 300.0;
    const Result<FlightResult> a = fly(s, o, planner);
    REQUIRE(a.ok());
    CHECK(a->popups[0].deferred);
    check_same_record(s, *a, reference_fly(s, o, planner));
    o.max_time_s = 60.0;
    const Result<FlightResult> c = fly(s, o, planner);
    REQUIRE(c.ok());
    CHECK(c->end_reason == "time limit");
    CHECK(c->total_time_s == Approx(60.0));
    check_same_record(s, *c, reference_fly(s, o, planner));
  }
}

TEST_CASE("summary_json appends extra members after the stable ones", "[hil][recorder]") {
  const Scenario s = load("u-trap-20");
  FlightOptions o = options_for(s);
  o.max_time_s = 5.0;
  const Result<FlightResult> r = fly(s, o, exact_planner());
  REQUIRE(r.ok());
  const std::string plain = summary_json(s, *r, 1);
  const std::string extra = summary_json(s, *r, 1, R"({"dds": {"mode": "lockstep", "latency_us": {"p50": 1.5}}})");
  const auto j = nlohmann::ordered_json::parse(extra);
  CHECK(j.back()["mode"] == "lockstep");
  CHECK(j["dds"]["latency_us"]["p50"] == 1.5);
  auto without = j;
  without.erase("dds");
  CHECK(without.dump(2) + "\n" == plain);
}
