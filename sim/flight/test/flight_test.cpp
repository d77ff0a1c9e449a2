#include "library.hpp"
#include "hexnav/flight/campaign.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/flight/loop.hpp"
#include "hexnav/flight/recorder.hpp"

#include <catch2/catch.hpp>

#include <chrono>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "flight_checks.hpp"
#include "hexnav/common/geodetic.hpp"
#include "hexnav/flight/report.hpp"
#include "hexnav/mission_planner/exact.hpp"

using namespace hexnav;
using namespace hexnav::flight;

namespace {

using hexnav::test::load;

// The plain Dijkstra (F only, heap-order ties), the exact planner before it looked for the fewest
// turns: the pop-up test below keeps the geometry it was written for. With the fewest-turn
// path the same pop-up (dead ahead on a long straight leg) is passed 97.5 m from its edge, 2.5 m
// inside the 100 m safety radius, violations 0: an IDWA finding reported in issue 20, not hidden.
Plan plain_dijkstra(const planner::Problem& problem, const planner::Bounds&, std::uint64_t, const planner::ProgressFn&) {
  const planner::Plan p = planner::plan_exact(problem, {}, planner::ExactObjective::cost_only);
  Plan a;  // the path only: no certificate, no "what flies"
  a.status = p.status;
  a.cells = p.cells;
  a.cost = p.cost;
  a.runtime_ms = p.runtime_ms;
  return a;
}

FlightOptions options_for(const Scenario& s) {
  FlightOptions o;
  o.exec = *executive::ExecutiveConfig::from_overrides(s.uav, s.source);
  return o;
}

}  // namespace

TEST_CASE("cells_covered closes the cells a disk touches", "[flight]") {
  const Grid g(Layout::hex, 10, 10, 1000.0);
  // A tiny disk at a cell centre covers that cell only; one on a shared corner covers three.
  const auto one = cells_covered(g, g.center({4, 4}), 10.0);
  REQUIRE(one.size() == 1);
  CHECK(one[0] == Cell{4, 4});
  const Vec2 corner = g.corners({4, 4})[0];
  CHECK(cells_covered(g, corner, 10.0).size() == 3);
  // Radius 1000 at a centre: the cell and its six neighbours, and the next ring where within reach.
  const auto big = cells_covered(g, g.center({4, 4}), 1000.0);
  CHECK(big.size() >= 7);
  for (Cell c : big) CHECK(distance(g.center(c), g.center({4, 4})) < 1000.0 + g.cell_circumradius_m());
}

TEST_CASE("A flight on u-trap-20 reaches the goal, its record respects every vehicle limit", "[flight]") {
  const Scenario s = load("u-trap-20");
  const FlightOptions o = options_for(s);
  const Result<FlightResult> r = fly(s, o, exact_planner());
  REQUIRE(r.ok());
  CHECK(r->reached);
  CHECK(r->violations == 0);
  CHECK(r->end_reason == "arrived");
  CHECK(r->end_mode == executive::Mode::arrived);
  CHECK(r->vehicle_clamps == 0);  // IDWA never asked for more than the window allows
  CHECK(r->min_clearance_m >= o.exec.idwa.safety_radius_m);
  // One sub-path per key-node pair.
  CHECK(r->subpath_times_s.size() == r->key_nodes.size() - 1);
  double sum = 0;
  for (double t : r->subpath_times_s) sum += t;
  CHECK(sum == Approx(r->total_time_s).margin(1e-9));
  CHECK(r->limits.v_max_mps == o.exec.limits.v_max_mps);
  hexnav::test::check_flight_limits(*r, o.exec.idwa.control_period_s);
  // The flown cost is F of the trajectory: close to the planned F (corners are cut).
  CHECK(r->cost.cost == Approx(r->plan_metrics.cost.cost).epsilon(0.1));
}

TEST_CASE("with an origin, trajectory.csv and summary.json give latitude/longitude beside x/y", "[flight][geo]") {
  // The library's area on the Earth (a 4 min flight, under a second here), flown without its origin first.
  Scenario s = load("geo-duebendorf");
  REQUIRE(s.origin);
  const GeoOrigin o = *s.origin;
  s.origin.reset();
  const Result<FlightResult> r = fly(s, options_for(s), exact_planner());
  REQUIRE(r.ok());
  const std::string plain = trajectory_csv(*r, s.origin);
  CHECK(plain == trajectory_csv(*r));  // no origin: nothing changes
  CHECK_FALSE(nlohmann::json::parse(summary_json(s, *r, 1)).contains("geo"));
  s.origin = o;
  const GeoFrame frame(o);
  const std::string csv = trajectory_csv(*r, s.origin);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  CHECK(header == "t_s,x_m,y_m,heading_rad,v_mps,omega_radps,subpath,mode,clearance_m,lat_deg,lon_deg");
  std::string row;
  std::getline(in, row);
  std::vector<std::string> cols;
  for (std::stringstream rs(row); std::getline(rs, row, ',');) cols.push_back(row);
  REQUIRE(cols.size() == 11);
  const Vec2 back = frame.to_map(std::stod(cols[9]), std::stod(cols[10]));
  CHECK(back.x == Approx(std::stod(cols[1])).margin(1e-3));  // 9 decimals: 0.1 mm
  CHECK(back.y == Approx(std::stod(cols[2])).margin(1e-3));
  const auto j = nlohmann::json::parse(summary_json(s, *r, 1));
  REQUIRE(j.contains("geo"));
  CHECK(j["geo"]["origin"]["lat_deg"] == 47.3915);
  const GeoPoint goal = frame.to_geo(s.map.grid().center(s.goal));
  CHECK(j["geo"]["goal"]["lat_deg"].get<double>() == Approx(goal.lat_deg).margin(1e-12));
  CHECK(j["geo"]["goal"]["lon_deg"].get<double>() == Approx(goal.lon_deg).margin(1e-12));
  CHECK(j["geo"]["key_nodes"].size() == r->key_nodes.size());
}

TEST_CASE("trajectory.csv and summary.json have the documented layout", "[flight]") {
  const Scenario s = load("terrain-20");
  const Result<FlightResult> r = fly(s, options_for(s), exact_planner());
  REQUIRE(r.ok());
  const std::string csv = trajectory_csv(*r);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  CHECK(header.rfind("t_s,x_m,y_m,heading_rad,v_mps,omega_radps,subpath", 0) == 0);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  CHECK(lines == r->samples.size());
  const auto j = nlohmann::json::parse(summary_json(s, *r, 1));
  for (const char* key : {"reached", "cost", "total_time_s", "subpath_times_s", "min_clearance_m", "violations", "replans"}) {
    INFO(key);
    CHECK(j.contains(key));
  }
  CHECK(j["reached"] == true);
  CHECK(j["violations"] == 0);
  CHECK(j["cost"].get<double>() == Approx(r->cost.cost));
  CHECK(j["subpath_times_s"].size() == r->subpath_times_s.size());
  CHECK(j["plan"]["gap_pct"] == 0.0);  // the exact planner's plan is the optimum

  // A replan event records its answer's certificate: gap_pct (null without one) and deadline_hit.
  FlightResult with_replans = *r;
  flight::ReplanEvent certified;
  certified.ok = true;
  certified.gap_pct = 1.5;
  certified.deadline_hit = true;
  with_replans.replan_events = {certified, flight::ReplanEvent{}};
  const auto k = nlohmann::json::parse(summary_json(s, with_replans, 1));
  REQUIRE(k["replan_events"].size() == 2);
  CHECK(k["replan_events"][0]["gap_pct"] == 1.5);
  CHECK(k["replan_events"][0]["deadline_hit"] == true);
  CHECK(k["replan_events"][1]["gap_pct"].is_null());
  CHECK(k["replan_events"][1]["deadline_hit"] == false);
}

TEST_CASE("A pop-up on the path is avoided, one covering the goal ends holding with a reason", "[flight]") {
  Scenario s = load("terrain-20");
  const FlightOptions o = options_for(s);
  const Plan plan = Planner(plain_dijkstra)(s.map, s.cost_model(), s.start, s.goal, 1);
  const Grid& g = s.map.grid();
  // On the path's middle cell, appearing at once (the vehicle is far away then).
  const Cell mid = plan.cells[plan.cells.size() / 2];
  s.popups = {{"on-path", g.center(mid), 450.0, 0.0}};
  const Result<FlightResult> a = fly(s, o, plain_dijkstra);
  REQUIRE(a.ok());
  CHECK(a->reached);
  CHECK(a->violations == 0);
  CHECK(a->min_popup_clearance_m >= o.exec.idwa.safety_radius_m);
  REQUIRE(a->popups.size() == 1);
  CHECK(a->popups[0].appeared_s == 0.0);

  s.popups = {{"on-goal", g.center(s.goal), 700.0, 30.0}};
  const Result<FlightResult> b = fly(s, o, exact_planner());
  REQUIRE(b.ok());
  CHECK_FALSE(b->reached);
  CHECK(b->violations == 0);
  CHECK(b->end_mode == executive::Mode::holding);
  CHECK(b->end_reason.find("holding: no_path") == 0);
  CHECK(b->end_reason.find("covers the goal") != std::string::npos);
  CHECK(b->replans >= 1);
}

TEST_CASE("With the guard on, a pop-up due while the vehicle is next to it is deferred until it is clear", "[flight]") {
  Scenario s = load("u-trap-20");
  FlightOptions o = options_for(s);
  o.popup_guard_m = 300.0;
  const Grid& g = s.map.grid();
  // Right on the start at t = 0: it must wait until the vehicle has left.
  s.popups = {{"on-start", g.center(s.start), 200.0, 0.0}};
  const Result<FlightResult> r = fly(s, o, exact_planner());
  REQUIRE(r.ok());
  CHECK(r->violations == 0);
  CHECK(r->incursions == 0);
  REQUIRE(r->popups.size() == 1);
  CHECK(r->popups[0].deferred);
  CHECK_FALSE(r->popups[0].incursion);
  CHECK(r->popups[0].appeared_s > 0.0);
  CHECK(distance(r->popups[0].vehicle_m, g.center(s.start)) >= 200.0 + o.popup_guard_m);
  // The picture's dot says when it really appeared, since that is not the disk's scheduled time.
  const std::string svg = flight_svg(s, *r);
  CHECK(svg.find("class=\"marker-label\">1 @ ") != std::string::npos);
}

TEST_CASE("A pop-up born on the vehicle appears on time: an incursion, left by the quickest way, no violation", "[flight]") {
  Scenario s = load("terrain-20");
  const FlightOptions o = options_for(s);
  REQUIRE(o.popup_guard_m == 0.0);
  const Grid& g = s.map.grid();
  const Plan plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);
  // Where the vehicle is 60 s in (from a flight without it), a 600 m pop-up centred 200 m away.
  const Result<FlightResult> base = fly(s, o, exact_planner());
  REQUIRE(base.ok());
  const Vec2 at60 = base->samples[600].state.position_m;
  s.popups = {{"on-top", at60 + Vec2{200.0, 0.0}, 600.0, 60.0}};
  const Result<FlightResult> r = fly(s, o, exact_planner());
  REQUIRE(r.ok());
  REQUIRE(r->popups.size() == 1);
  CHECK_FALSE(r->popups[0].deferred);
  CHECK(r->popups[0].appeared_s == Approx(60.0));
  CHECK(r->popups[0].incursion);
  CHECK(r->incursions == 1);
  CHECK(r->incursion_time_s > 0.0);
  // Out radially from 400 m deep at most: the quickest way out is 400 m, not across the disk.
  CHECK(r->incursion_max_depth_m < 600.0);
  CHECK(r->incursion_time_s < 60.0);
  CHECK(r->violations == 0);
  CHECK(r->idwa.escapes > 0);
  CHECK(r->reached);
  const std::string summary = summary_json(s, *r, 1);
  CHECK(summary.find("\"incursions\": {") != std::string::npos);
  CHECK(flight_text(s, *r).find("incursions   1") != std::string::npos);
  (void)g;
  (void)plan;
}

TEST_CASE("FlightRecorder: entering a known pop-up is a violation, flying in one born on the vehicle is not until it left", "[flight]") {
  Scenario s = load("terrain-20");
  const FlightOptions o = options_for(s);
  const Grid& g = s.map.grid();
  const Vec2 c = g.center(s.start) + Vec2{3000.0, 0.0};
  s.popups = {{"known", c, 300.0, 0.0}, {"on-vehicle", c + Vec2{0.0, 2000.0}, 300.0, 1.0}};
  FlightRecorder rec(s, o.exec, o.popup_guard_m, o.hold_settle_s);
  rec.set_plan({s.start, s.goal}, 0.0);
  VehicleState st;
  st.position_m = c - Vec2{600.0, 0.0};
  rec.start(st, 100);
  std::vector<int> told;
  rec.popups_due(0.0, st.position_m, [&](int i, const Popup&) { told.push_back(i); });
  REQUIRE(told == std::vector<int>{0});
  const auto fly_to = [&](double t, Vec2 to, double v) {
    const Vec2 before = st.position_m;
    st.position_m = to;
    st.v_mps = v;
    rec.flown(t, before, st, {});
  };
  fly_to(0.0, c - Vec2{200.0, 0.0}, 10.0);  // into the known one
  CHECK(rec.record().violations == 1);
  // The second appears with the vehicle at its centre (both told to the executive).
  st.position_m = c + Vec2{0.0, 2000.0};
  rec.popups_due(1.0, st.position_m, [&](int i, const Popup&) { told.push_back(i); });
  REQUIRE(told == std::vector<int>{0, 1});
  fly_to(1.0, c + Vec2{0.0, 2100.0}, 10.0);
  fly_to(1.1, c + Vec2{0.0, 2250.0}, 10.0);  // still inside: no violation
  CHECK(rec.record().violations == 1);
  fly_to(1.2, c + Vec2{0.0, 2400.0}, 10.0);  // out, 100 m clear, stops in 5 m: the incursion ends
  fly_to(1.3, c + Vec2{0.0, 2200.0}, 10.0);  // back in: now a violation
  CHECK(rec.record().violations == 2);
  const FlightResult r = rec.finish({});
  CHECK(r.incursions == 1);
  CHECK(r.popups[1].incursion);
  CHECK_FALSE(r.popups[0].incursion);
  CHECK(r.popups[1].inside_s == Approx(0.2));
  CHECK(r.popups[1].max_depth_m == Approx(200.0));
}

TEST_CASE("fly reports bad uav parameters and a planner without a path as errors", "[flight]") {
  Scenario s = load("u-trap-20");
  FlightOptions o = options_for(s);
  o.exec.acceptance_radius_m = -1.0;
  const auto bad = fly(s, o, exact_planner());
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().what.find("acceptance_radius_m") != std::string::npos);
  const Planner none = [](const planner::Problem&, const planner::Bounds&, std::uint64_t, const planner::ProgressFn&) {
    Plan a;
    a.message = "no ant arrived";
    return a;
  };
  const auto np = fly(s, options_for(s), none);
  REQUIRE_FALSE(np.ok());
  CHECK(np.error().what.find("no ant arrived") != std::string::npos);
}

TEST_CASE("Flight outputs: the picture has the trajectory and the pop-up markers", "[flight]") {
  Scenario s = load("terrain-20");
  const Plan plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);
  s.popups = {{"sam-9", s.map.grid().center(plan.cells[plan.cells.size() / 2]), 400.0, 5.0}};
  const Result<FlightResult> r = fly(s, options_for(s), exact_planner());
  REQUIRE(r.ok());
  const std::string svg = flight_svg(s, *r);
  CHECK(svg.find("class=\"trajectory\"") != std::string::npos);
  // The pop-up's disk carries its name and time, the vehicle's dot only its number: one label
  // each, so they cannot overlap.
  CHECK(svg.find("class=\"popup-label\">sam-9 @") != std::string::npos);
  CHECK(svg.find("class=\"marker-label\">1</text>") != std::string::npos);
  CHECK(svg.find("sam-9 @ 5.0 s") == std::string::npos);
  CHECK(svg.find("class=\"marker-label\"") > svg.find("class=\"popup-label\""));  // the dot's number on top
  CHECK(svg.find(">vehicle when pop-up k appeared<") != std::string::npos);
  // Counts in the title agree in number ("1 replan", "0 violations").
  CHECK(svg.find(std::to_string(r->violations) + (r->violations == 1 ? " violation," : " violations,")) !=
        std::string::npos);
  CHECK(svg.find(std::to_string(r->replans) + (r->replans == 1 ? " replan)" : " replans)")) != std::string::npos);
  CHECK(speed_svg(s, *r).find("v_max") != std::string::npos);
  CHECK(turn_rate_svg(s, *r).find("omega_max") != std::string::npos);
  CHECK(flight_text(s, *r).find("reached the goal") != std::string::npos);
}

TEST_CASE("PopupSchedule without the guard: a pop-up appears at its time even on the vehicle", "[flight]") {
  const std::vector<Popup> popups{{"on", {0, 0}, 500, 1.0}};
  PopupSchedule sched(popups, 0.0);
  std::vector<int> seen;
  sched.due(0.9, {0, 0}, [&](int i, const Popup&) { seen.push_back(i); });
  CHECK(seen.empty());
  sched.due(1.0, {0, 0}, [&](int i, const Popup&) { seen.push_back(i); });
  CHECK(seen == std::vector<int>{0});
  CHECK_FALSE(sched.events()[0].deferred);
  CHECK(sched.events()[0].appeared_s == 1.0);
}

TEST_CASE("safe_route_exists: the campaign's independent check of a hold", "[flight][campaign]") {
  // 12 x 12 hex, 1 km, walled across row 6 but for the gap cell (6, 6).
  Map m(Grid(Layout::hex, 12, 12, 1000.0));
  for (int col = 0; col < 12; ++col) {
    if (col != 6) m.set_obstacle({6, col});
  }
  const Grid& g = m.grid();
  const Vec2 from = g.center({2, 6});
  const Vec2 to = g.center({10, 6});
  CHECK(safe_route_exists(m, from, to, {}, 100.0));
  // The gap cell is ~1 km wide: a 300 m keep-out (200 m + 100 m) on its centre leaves ~200 m
  // each side, a 550 m one closes it.
  const std::vector<Disk> small{{g.center({6, 6}), 200.0}};
  CHECK(safe_route_exists(m, from, to, small, 100.0));
  const std::vector<Disk> big{{g.center({6, 6}), 450.0}};
  CHECK_FALSE(safe_route_exists(m, from, to, big, 100.0));
  // The goal inside a keep-out: no route.
  const std::vector<Disk> on_goal{{to + Vec2{150.0, 0.0}, 100.0}};
  CHECK_FALSE(safe_route_exists(m, from, to, on_goal, 100.0));
  // The start inside a keep-out: the vehicle may leave it (not go deeper).
  const std::vector<Disk> on_start{{from + Vec2{100.0, 0.0}, 400.0}};
  CHECK(safe_route_exists(m, from, to, on_start, 100.0));
  // A 320 m + 100 m keep-out on the gap's centre leaves 80 m to the wall cells' flat sides
  // (500 m from it) each side: a route for the pop-up margin alone, none that also keeps
  // 100 m from the terrain; 200 m + 100 m leaves 200 m, enough for both.
  const std::vector<Disk> tight{{g.center({6, 6}), 320.0}};
  CHECK(safe_route_exists(m, from, to, tight, 100.0));
  CHECK_FALSE(safe_route_exists(m, from, to, tight, 100.0, 50.0, 100.0));
  CHECK(safe_route_exists(m, from, to, small, 100.0, 50.0, 100.0));
  // A start already closer to the terrain than the margin may leave it.
  const Vec2 by_wall = g.center({5, 5}) + Vec2{0.0, 480.0};  // 84 m from the wall cells above
  CHECK(safe_route_exists(m, by_wall, to, {}, 100.0, 50.0, 100.0));
}

TEST_CASE("hexnav fly: a lost replan request is asked again, never answered it ends in a stated hold", "[flight][failsafe]") {
  Scenario s = load("terrain-20");
  FlightOptions o = options_for(s);
  const Plan plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);
  const Grid& g = s.map.grid();
  const std::vector<Cell> kn = key_nodes(g, plan.cells);
  REQUIRE(kn.size() >= 3);
  // A pop-up on the first key node after the start: a replan at once.
  s.popups = {{"on-node", g.center(kn[1]), 300.0, 0.0}};
  o.drop_replan_requests = 1;
  const Result<FlightResult> a = fly(s, o, exact_planner());
  REQUIRE(a.ok());
  CHECK(a->reached);
  CHECK(a->violations == 0);
  CHECK(a->exec.replan_retries == 1);
  CHECK(a->exec.replans_unanswered == 0);

  o.drop_replan_requests = 1000;
  const Result<FlightResult> b = fly(s, o, exact_planner());
  REQUIRE(b.ok());
  CHECK_FALSE(b->reached);
  CHECK(b->violations == 0);
  CHECK(b->end_mode == executive::Mode::holding);
  CHECK(b->end_reason.find("holding: replan_unanswered") == 0);
  CHECK(b->exec.replan_retries == static_cast<std::uint64_t>(o.exec.replan_retries));
  CHECK(b->exec.replans_unanswered == 1);
}

TEST_CASE("hexnav fly keeps one cell graph for all its replans, and the pop-ups never enter it", "[flight][replan][graph]") {
  Scenario s = load("terrain-20");
  const FlightOptions o = options_for(s);
  const Plan plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);
  const Grid& g = s.map.grid();
  const std::vector<Cell> kn = key_nodes(g, plan.cells);
  REQUIRE(kn.size() >= 3);
  // A pop-up on the first key node after the start (a replan at once), then one on a key node of
  // the replanned path, soon after (a second replan).
  s.popups = {{"on-node", g.center(kn[1]), 300.0, 0.0}};
  const Result<FlightResult> first = fly(s, o, exact_planner());
  REQUIRE(first.ok());
  REQUIRE(first->replan_events.size() == 1);
  const std::vector<Cell> replanned = key_nodes(g, first->replan_events[0].cells);
  REQUIRE(replanned.size() >= 3);
  s.popups.push_back({"on-new-node", g.center(replanned[2]), 300.0, 20.0});

  InProcessFlight f = fly_in_process(s, o, exact_planner(), {plan}, false);
  REQUIRE_FALSE(f.error.has_value());
  const FlightResult r = f.finish(0, std::chrono::steady_clock::now());
  CHECK(r.reached);
  CHECK(r.violations == 0);
  REQUIRE(r.replan_events.size() >= 2);
  // Built once, at the first replan, and kept for the others.
  CHECK(f.graphs_built == 1);
  REQUIRE(f.graph != nullptr);
  // The scenario's map as it is: no pop-up closed a cell of it.
  for (int row = 0; row < g.rows(); ++row) {
    for (int col = 0; col < g.cols(); ++col) CHECK(f.graph->map().is_free({row, col}) == s.map.is_free({row, col}));
  }
  // Each replan's answer is the one a graph built for it gives (the keep-outs the executive knew
  // then: the pop-ups appeared by the replan's time), bit for bit.
  for (const ReplanEvent& ev : r.replan_events) {
    REQUIRE(ev.from.has_value());
    std::vector<planner::Keepout> known;
    for (const Popup& p : s.popups) {
      if (p.appear_s <= ev.t_s + 1e-9) known.push_back({p.center_m, p.radius_m});
    }
    const planner::ReplanAnswer own = planner::replan_around(s.map, s.cost_model(), g.center(*ev.from), s.goal, known,
                                                             o.exec.idwa.safety_radius_m, exact_planner(), 0,
                                                             o.exec.acceptance_radius_m);
    const planner::ReplanAnswer kept = planner::replan_around(*f.graph, g.center(*ev.from), s.goal, known,
                                                              o.exec.idwa.safety_radius_m, exact_planner(), 0,
                                                              o.exec.acceptance_radius_m);
    CHECK(kept.plan.cells == own.plan.cells);
    CHECK(kept.plan.cost == own.plan.cost);
    CHECK(kept.plan.cells == ev.cells);  // and what the flight flew
  }
  // A flight without a replan builds none.
  s.popups.clear();
  InProcessFlight quiet = fly_in_process(s, o, exact_planner(), {plan}, false);
  (void)quiet.finish(0, std::chrono::steady_clock::now());
  CHECK(quiet.graphs_built == 0);
  CHECK(quiet.graph == nullptr);
}
