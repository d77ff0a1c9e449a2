#include "library.hpp"
#include "hexnav/flight/flight.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "flight_checks.hpp"
#include "hexnav/flight/report.hpp"

using namespace hexnav;
using namespace hexnav::flight;

namespace {

using hexnav::test::load;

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
}

TEST_CASE("A pop-up on the path is avoided, one covering the goal ends holding with a reason", "[flight]") {
  Scenario s = load("terrain-20");
  const FlightOptions o = options_for(s);
  const PlanAnswer plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);
  const Grid& g = s.map.grid();
  // On the path's middle cell, appearing at once (the vehicle is far away then).
  const Cell mid = plan.cells[plan.cells.size() / 2];
  s.popups = {{"on-path", g.center(mid), 450.0, 0.0}};
  const Result<FlightResult> a = fly(s, o, exact_planner());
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

TEST_CASE("A pop-up due while the vehicle is next to it is deferred until it is clear", "[flight]") {
  Scenario s = load("u-trap-20");
  FlightOptions o = options_for(s);
  const Grid& g = s.map.grid();
  // Right on the start at t = 0: it must wait until the vehicle has left.
  s.popups = {{"on-start", g.center(s.start), 200.0, 0.0}};
  const Result<FlightResult> r = fly(s, o, exact_planner());
  REQUIRE(r.ok());
  CHECK(r->violations == 0);
  REQUIRE(r->popups.size() == 1);
  CHECK(r->popups[0].deferred);
  CHECK(r->popups[0].appeared_s > 0.0);
  CHECK(distance(r->popups[0].vehicle_m, g.center(s.start)) >= 200.0 + o.popup_guard_m);
}

TEST_CASE("fly reports bad uav parameters and a planner without a path as errors", "[flight]") {
  Scenario s = load("u-trap-20");
  FlightOptions o = options_for(s);
  o.exec.acceptance_radius_m = -1.0;
  const auto bad = fly(s, o, exact_planner());
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().what.find("acceptance_radius_m") != std::string::npos);
  const Planner none = [](const Map&, const CostModel&, Cell, Cell, std::uint64_t) {
    PlanAnswer a;
    a.message = "no ant arrived";
    return a;
  };
  const auto np = fly(s, options_for(s), none);
  REQUIRE_FALSE(np.ok());
  CHECK(np.error().what.find("no ant arrived") != std::string::npos);
}

TEST_CASE("Flight outputs: the picture has the trajectory and the pop-up markers", "[flight]") {
  Scenario s = load("terrain-20");
  const PlanAnswer plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);
  s.popups = {{"sam-9", s.map.grid().center(plan.cells[plan.cells.size() / 2]), 400.0, 5.0}};
  const Result<FlightResult> r = fly(s, options_for(s), exact_planner());
  REQUIRE(r.ok());
  const std::string svg = flight_svg(s, *r);
  CHECK(svg.find("class=\"trajectory\"") != std::string::npos);
  CHECK(svg.find("sam-9 @ 5.0 s") != std::string::npos);
  CHECK(speed_svg(s, *r).find("v_max") != std::string::npos);
  CHECK(turn_rate_svg(s, *r).find("omega_max") != std::string::npos);
  CHECK(flight_text(s, *r).find("reached the goal") != std::string::npos);
}

TEST_CASE("hexnav fly: a lost replan request is asked again, never answered it ends in a stated hold", "[flight][failsafe]") {
  Scenario s = load("terrain-20");
  FlightOptions o = options_for(s);
  const PlanAnswer plan = exact_planner()(s.map, s.cost_model(), s.start, s.goal, 1);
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
