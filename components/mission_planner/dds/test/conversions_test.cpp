#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <utility>

#include "hexnav/common/path.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/mission_planner/adapter/answer.hpp"
#include "hexnav/mission_planner/adapter/conversions.hpp"

using namespace hexnav;
using namespace hexnav::planner::adapter;
using hexnav::dds::Sample;

namespace {

const char* kYaml = R"(name: small
grid:
  rows: 8
  cols: 10
  spacing_m: 1000
  obstacles: [[2, 3], [3, 3], [4, 3], [4, 4], [5, 6], [6, 6]]
start: [0, 0]
goal: [7, 9]
threats:
  - name: radar-1
    center_m: [5000, 3500]
    radius_m: 1800
    cost_per_km: {dist: zigzag, params: [0.5, 1.0, 2.0]}
)";

// The ground station's part: the scenario text read here, sent as the request's fields (the
// planner never sees the text).
void set_scenario_text(hexnav_msg_MissionRequest& r, const char* yaml, const char* source) {
  const auto s = parse_scenario(yaml, source);
  REQUIRE(s);
  REQUIRE_FALSE(hexnav::dds::set_scenario_fields(r, *s));
}

Mission small_mission(std::uint64_t seed, hexnav_msg_PlanAlgorithm algorithm = hexnav_msg_ALGO_ICACO) {
  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = 1;
  r->mission_id = 7;
  r->seed = seed;
  r->algorithm = algorithm;
  set_scenario_text(*r, kYaml, "small.yaml");
  auto m = mission_from_request(*r);
  REQUIRE(m);
  return std::move(*m);
}

// A valid request with two disks, for the error cases to spoil one field each.
struct ReplanSample {
  Sample<hexnav_msg_ReplanRequest> r;
  ReplanSample() {
    r->vehicle_id = 1;
    r->mission_id = 7;
    r->request_id = 2;
    r->reason = hexnav_msg_REPLAN_SUBPATH_BLOCKED;
    r->from_m = {1500.0, 866.0};
    hexnav::dds::reserve(r->avoid, 2);
    r->avoid._length = 2;
    r->avoid._buffer[0] = {1, 3, {4000.0, 2000.0}, 600.0};
    r->avoid._buffer[1] = {1, 5, {7000.0, 5000.0}, 800.0};
    r->inflation_m = 100.0;
  }
};

std::string replan_error(void (*spoil)(hexnav_msg_ReplanRequest&)) {
  ReplanSample s;
  spoil(*s.r);
  auto got = replan_from_request(*s.r);
  REQUIRE_FALSE(got);
  return got.error().to_string();
}

}  // namespace

TEST_CASE("a sound replan request converts with its disks and numbering", "[planner_dds][conversions]") {
  ReplanSample s;
  auto got = replan_from_request(*s.r);
  REQUIRE(got);
  CHECK(got->request_id == 2);
  CHECK(got->plan_id() == 3);
  CHECK(got->reason == ReplanReason::subpath_blocked);
  CHECK(got->from_m.x == 1500.0);
  REQUIRE(got->avoid.size() == 2);
  CHECK(got->avoid[1].center_m.y == 5000.0);
  CHECK(got->avoid[1].radius_m == 800.0);
  CHECK(got->inflation_m == 100.0);
  CHECK_FALSE(check_mission(*s.r, 7));
}

TEST_CASE("bad replan requests are errors naming the sample and the field", "[planner_dds][conversions]") {
  CHECK(replan_error([](auto& r) { r.avoid._buffer[1].radius_m = std::nan(""); }) ==
        "replan_request(vehicle 1, mission 7, request 2).avoid[1].radius_m: must be in (0, 1e6], got nan");
  CHECK_THAT(replan_error([](auto& r) { r.avoid._buffer[0].radius_m = 0; }), Catch::Contains(".avoid[0].radius_m: must be in (0, 1e6], got 0"));
  CHECK_THAT(replan_error([](auto& r) { r.avoid._buffer[0].radius_m = 2e6; }), Catch::Contains(".avoid[0].radius_m"));
  CHECK_THAT(replan_error([](auto& r) { r.avoid._buffer[1].center_m.x_m = INFINITY; }), Catch::Contains(".avoid[1].center_m: must be finite, got [inf, 5000]"));
  CHECK_THAT(replan_error([](auto& r) { r.request_id = 0; }), Catch::Contains("request 0).request_id: must be in 1..4294967294, got 0"));
  CHECK_THAT(replan_error([](auto& r) { r.request_id = 0xFFFFFFFFu; }), Catch::Contains(".request_id"));
  CHECK_THAT(replan_error([](auto& r) { r.from_m.y_m = std::nan(""); }), Catch::Contains("request 2).from_m: must be finite"));
  CHECK_THAT(replan_error([](auto& r) { r.inflation_m = -1; }), Catch::Contains(".inflation_m: must be finite and >= 0, got -1"));
  CHECK_THAT(replan_error([](auto& r) { r.inflation_m = std::nan(""); }), Catch::Contains(".inflation_m"));
  CHECK_THAT(replan_error([](auto& r) {
               const std::int32_t nine = 9;
               std::memcpy(&r.reason, &nine, sizeof nine);
             }),
             Catch::Contains(".reason: unknown reason 9"));

  ReplanSample other;
  other.r->mission_id = 6;
  const auto e = check_mission(*other.r, 7);
  REQUIRE(e);
  CHECK(e->to_string() == "replan_request(vehicle 1, mission 6, request 2).mission_id: 6 is not the vehicle's current mission 7");
  CHECK_THAT(check_mission(*other.r, 0)->to_string(), Catch::Contains("vehicle 1 has no mission"));
}

TEST_CASE("a mission request needs a known algorithm on top of a valid scenario", "[planner_dds][conversions]") {
  const Mission m = small_mission(42, hexnav_msg_ALGO_CACO);
  CHECK(m.algorithm == Algorithm::caco);
  CHECK(m.seed == 42);
  CHECK(m.scenario.map.grid().cols() == 10);

  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = 3;
  r->mission_id = 8;
  const std::int32_t seven = 7;
  std::memcpy(&r->algorithm, &seven, sizeof seven);
  set_scenario_text(*r, kYaml, "small.yaml");
  auto bad = mission_from_request(*r);
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().to_string(), Catch::StartsWith("mission_request(vehicle 3, mission 8).algorithm: unknown algorithm 7"));
  // mission_id 0 is named first, whatever else is wrong.
  r->mission_id = 0;
  CHECK_THAT(mission_from_request(*r).error().to_string(), Catch::Contains("mission_id must be > 0"));
}

TEST_CASE("a mission request's replan_deadline_ms: 0 the service's default, > 0 its own, < 0 none, NaN, inf, huge rejected", "[planner_dds][conversions]") {
  const auto request = [](double deadline_ms) {
    auto r = std::make_unique<Sample<hexnav_msg_MissionRequest>>();
    (*r)->vehicle_id = 2;
    (*r)->mission_id = 9;
    (*r)->algorithm = hexnav_msg_ALGO_ICACO;
    (*r)->replan_deadline_ms = deadline_ms;
    set_scenario_text(**r, kYaml, "small.yaml");
    return r;
  };
  const auto budget = [&](double deadline_ms, double service_default) {
    const auto r = request(deadline_ms);
    auto m = mission_from_request(**r, service_default);
    REQUIRE(m);
    return m->replan_deadline_ms;
  };
  CHECK(budget(0.0, 50.0) == 50.0);   // a writer that leaves it zero: the service's --replan-deadline-ms
  CHECK(budget(0.0, 0.0) == 0.0);     // ... which may be "none"
  CHECK(budget(-0.0, 25.0) == 25.0);
  CHECK(budget(12.5, 50.0) == 12.5);  // its own
  CHECK(budget(12.5, 0.0) == 12.5);
  CHECK(budget(3.6e6, 50.0) == 3.6e6);
  CHECK(budget(-1.0, 50.0) == 0.0);   // none, whatever the service's default
  CHECK(budget(-1e300, 50.0) == 0.0);
  {
    const auto r = request(0.0);
    CHECK(mission_from_request(**r)->replan_deadline_ms == planner::kDefaultReplanDeadlineMs);
  }
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL, 3.6e6 + 1.0, 1e9}) {
    INFO(bad);
    const auto r = request(bad);
    const auto m = mission_from_request(**r, 50.0);
    REQUIRE_FALSE(m);
    CHECK_THAT(m.error().to_string(),
               Catch::StartsWith("mission_request(vehicle 2, mission 9).replan_deadline_ms: must be finite and <= 3.6e6 ms"));
  }
  CHECK(mission_from_request(**request(std::nan("")), 50.0).error().to_string() ==
        "mission_request(vehicle 2, mission 9).replan_deadline_ms: must be finite and <= 3.6e6 ms (0: the planner's default, < 0: none), got nan");
}

TEST_CASE("a GlobalPath carries its answer's certificate: optimum, gap and deadline_hit, -1 without one", "[planner_dds][conversions]") {
  Sample<hexnav_msg_GlobalPath> p;
  // Exact: its own cost is the optimum, gap 0.
  const Mission exact = small_mission(3, hexnav_msg_ALGO_EXACT);
  Answer a = answer_mission(exact);
  REQUIRE(a.status == AnswerStatus::ok);
  to_global_path(a, &exact, 1, *p);
  CHECK(p->gap_pct == 0.0);
  CHECK(std::abs(p->optimum_cost - p->cost) <= 1e-9 * p->cost);
  CHECK_FALSE(p->deadline_hit);

  // ICACO: the gap to the exact optimum, as the planner certified it.
  const Mission icaco = small_mission(3);
  a = answer_mission(icaco);
  REQUIRE(a.status == AnswerStatus::ok);
  REQUIRE(a.gap_pct);
  REQUIRE(a.optimum_cost);
  to_global_path(a, &icaco, 1, *p);
  CHECK(p->gap_pct == *a.gap_pct);
  CHECK(p->optimum_cost == *a.optimum_cost);
  const double optimum = path_metrics(exact.scenario.map, exact.scenario.cost_model(), answer_mission(exact).cells).cost.cost;
  CHECK(std::abs(p->optimum_cost - optimum) <= 1e-6 * optimum);
  CHECK(std::abs(p->gap_pct - 100.0 * (p->cost - optimum) / optimum) <= 1e-6);

  // A replan the deadline ended says so.
  a.deadline_hit = true;
  to_global_path(a, &icaco, 1, *p);
  CHECK(p->deadline_hit);

  // CACO: no certificate.
  const Mission caco = small_mission(3, hexnav_msg_ALGO_CACO);
  a = answer_mission(caco);
  REQUIRE(a.status == AnswerStatus::ok);
  CHECK_FALSE(a.gap_pct);
  to_global_path(a, &caco, 1, *p);
  CHECK(p->gap_pct == -1.0);
  CHECK(p->optimum_cost == -1.0);
  CHECK_FALSE(p->deadline_hit);

  // A gap the planner could not make finite is no certificate either; nor is a rejection.
  Answer odd = answer_mission(icaco);
  odd.gap_pct = std::numeric_limits<double>::infinity();
  to_global_path(odd, &icaco, 1, *p);
  CHECK(p->gap_pct == -1.0);
  CHECK(p->optimum_cost == -1.0);
  Answer no = rejection(1, 7, 2, "replan_request(vehicle 1, mission 7, request 1).from_m: must be finite");
  no.deadline_hit = true;
  to_global_path(no, nullptr, 1, *p);
  CHECK(p->gap_pct == -1.0);
  CHECK(p->optimum_cost == -1.0);
  CHECK_FALSE(p->deadline_hit);
}

TEST_CASE("an answer becomes a GlobalPath with key nodes and metrics on the mission's map", "[planner_dds][conversions]") {
  const Mission m = small_mission(3, hexnav_msg_ALGO_EXACT);
  const Answer a = answer_mission(m);
  REQUIRE(a.status == AnswerStatus::ok);
  const auto expected = planner::exact_planner()(m.scenario.map, m.scenario.cost_model(), m.scenario.start, m.scenario.goal, 3);
  CHECK(a.cells == expected.cells);

  Sample<hexnav_msg_GlobalPath> p;
  to_global_path(a, &m, 123, *p);
  CHECK(p->vehicle_id == 1);
  CHECK(p->mission_id == 7);
  CHECK(p->plan_id == 1);
  CHECK(p->status == hexnav_msg_PLAN_OK);
  CHECK(std::string(p->reason).empty());
  CHECK(std::string(p->algorithm) == "exact");
  CHECK(p->seed == 3);
  CHECK(p->stamp_ns == 123);
  const Grid& g = m.scenario.map.grid();
  REQUIRE(p->cells._length == a.cells.size());
  for (std::uint32_t i = 0; i < p->cells._length; ++i) CHECK(Cell{p->cells._buffer[i].row, p->cells._buffer[i].col} == a.cells[i]);
  const auto keys = key_nodes(g, a.cells);
  REQUIRE(p->key_node_cells._length == keys.size());
  REQUIRE(p->key_nodes_m._length == keys.size());
  for (std::uint32_t i = 0; i < keys.size(); ++i) {
    CHECK(Cell{p->key_node_cells._buffer[i].row, p->key_node_cells._buffer[i].col} == keys[i]);
    CHECK(p->key_nodes_m._buffer[i].x_m == g.center(keys[i]).x);
    CHECK(p->key_nodes_m._buffer[i].y_m == g.center(keys[i]).y);
  }
  const PathMetrics pm = path_metrics(m.scenario.map, m.scenario.cost_model(), a.cells);
  CHECK(p->cost == pm.cost.cost);
  CHECK(p->length_km == pm.cost.length_km);
  CHECK(p->threat_cost == pm.cost.threat);
  CHECK(p->turns == pm.turns);

  // The same sample reused for a rejection: no path left behind in it.
  to_global_path(rejection(1, 7, 3, "replan_request(vehicle 1, mission 7, request 2).from_m: must be finite"), nullptr, 5, *p);
  CHECK(p->status == hexnav_msg_PLAN_REJECTED);
  CHECK(p->plan_id == 3);
  CHECK_THAT(std::string(p->reason), Catch::Contains(".from_m"));
  CHECK(p->cells._length == 0);
  CHECK(p->key_node_cells._length == 0);
  CHECK(p->key_nodes_m._length == 0);
  CHECK(p->cost == 0.0);
}

TEST_CASE("a GlobalPath carries its mission's geodetic origin, typed, and none without one", "[planner_dds][conversions][geo]") {
  Mission m = small_mission(3, hexnav_msg_ALGO_EXACT);
  const Answer a = answer_mission(m);
  REQUIRE(a.status == AnswerStatus::ok);
  Sample<hexnav_msg_GlobalPath> p;
  to_global_path(a, &m, 1, *p);
  CHECK_FALSE(p->has_origin);
  GeoOrigin o;
  o.point = {47.3977, 8.5456, 488.0};
  o.at_m = {-250.0, 125.0};
  m.scenario.origin = o;
  to_global_path(a, &m, 2, *p);
  REQUIRE(p->has_origin);
  CHECK(p->origin.lat_deg == 47.3977);
  CHECK(p->origin.lon_deg == 8.5456);
  CHECK(p->origin.alt_m == 488.0);
  CHECK(p->origin_at_m.x_m == -250.0);
  CHECK(p->origin_at_m.y_m == 125.0);
  CHECK(p->key_nodes_m._length > 0);
}

TEST_CASE("a pocket exit's point off the graph is flown between key nodes 0 and 1", "[planner_dds][conversions]") {
  const Mission m = small_mission(3, hexnav_msg_ALGO_EXACT);
  Answer a = answer_mission(m);
  REQUIRE(a.status == AnswerStatus::ok);
  const Grid& g = m.scenario.map.grid();
  a.key_nodes = key_nodes(g, a.cells);
  REQUIRE(a.key_nodes.size() >= 2);
  const Vec2 via = (g.center(a.key_nodes[0]) + g.center(a.key_nodes[1])) * 0.5 + Vec2{30.0, -20.0};
  a.via_m = via;
  Sample<hexnav_msg_GlobalPath> p;
  to_global_path(a, &m, 1, *p);
  REQUIRE(p->key_nodes_m._length == a.key_nodes.size() + 1);
  REQUIRE(p->key_node_cells._length == a.key_nodes.size() + 1);
  CHECK(p->key_nodes_m._buffer[0].x_m == g.center(a.key_nodes[0]).x);
  CHECK(p->key_nodes_m._buffer[1].x_m == via.x);
  CHECK(p->key_nodes_m._buffer[1].y_m == via.y);
  CHECK(Cell{p->key_node_cells._buffer[1].row, p->key_node_cells._buffer[1].col} == *g.cell_at(via));
  for (std::size_t i = 1; i < a.key_nodes.size(); ++i) {
    CHECK(p->key_nodes_m._buffer[i + 1].x_m == g.center(a.key_nodes[i]).x);
    CHECK(Cell{p->key_node_cells._buffer[i + 1].row, p->key_node_cells._buffer[i + 1].col} == a.key_nodes[i]);
  }
}

TEST_CASE("a replan answer is replan_around with seed + k and metrics from the vehicle's cell", "[planner_dds][conversions]") {
  Mission m = small_mission(10);
  m.replan_deadline_ms = 0.0;  // compared with a run without a deadline (the deadline: the next test)
  const Grid& g = m.scenario.map.grid();
  ReplanSample s;
  s.r->mission_id = m.mission_id;
  s.r->request_id = 4;
  s.r->from_m = {g.center({1, 1}).x, g.center({1, 1}).y};
  s.r->avoid._length = 1;
  s.r->avoid._buffer[0] = {1, 0, {g.center({3, 5}).x, g.center({3, 5}).y}, 400.0};
  s.r->inflation_m = 50.0;
  auto replan = replan_from_request(*s.r);
  REQUIRE(replan);
  const Answer a = answer_replan(m, *replan);
  REQUIRE(a.status == AnswerStatus::ok);
  CHECK(a.plan_id == 5);
  CHECK(a.seed == 14);
  const auto expected = planner::replan_around(m.scenario.map, m.scenario.cost_model(), replan->from_m, m.scenario.goal,
                                               replan->avoid, 50.0, planner::icaco_planner(), 14);
  CHECK(a.cells == expected.plan.cells);
  CHECK(a.cells.front() == Cell{1, 1});
  CHECK(std::find(a.cells.begin(), a.cells.end(), Cell{3, 5}) == a.cells.end());

  // A vehicle off the map: sound request, no path.
  replan->from_m = {-1e5, 0.0};
  const Answer off = answer_replan(m, *replan);
  CHECK(off.status == AnswerStatus::no_path);
  CHECK(off.reason == "the vehicle is not over a free cell");
  CHECK(off.cells.empty());
}

TEST_CASE("replans on the mission's kept cell graph answer as replans that build their own", "[planner_dds][conversions][graph]") {
  Mission m = small_mission(10);
  m.replan_deadline_ms = 0.0;  // no deadline: the same run either way, whatever the machine's speed
  const std::shared_ptr<const planner::CellGraph> kept = mission_graph(m);
  REQUIRE(kept);
  const Grid& g = m.scenario.map.grid();
  // One graph for the mission's life: plan 1 and replans around other disks from other cells.
  CHECK(answer_mission(m, nullptr, kept.get()).cells == answer_mission(m).cells);
  const std::pair<Cell, Cell> rounds[] = {{{1, 1}, {3, 5}}, {{2, 2}, {4, 6}}, {{0, 4}, {2, 6}}, {{5, 1}, {6, 4}}};
  std::uint32_t k = 0;
  for (const auto& [from, disk] : rounds) {
    ReplanSample s;
    s.r->mission_id = m.mission_id;
    s.r->request_id = ++k;
    s.r->from_m = {g.center(from).x, g.center(from).y};
    s.r->avoid._length = 1;
    s.r->avoid._buffer[0] = {1, 0, {g.center(disk).x, g.center(disk).y}, 700.0};
    s.r->inflation_m = 50.0;
    auto replan = replan_from_request(*s.r);
    REQUIRE(replan);
    const Answer own = answer_replan(m, *replan);
    const Answer on_kept = answer_replan(m, *replan, nullptr, kept.get());
    INFO("replan " << k << ": " << own.reason);
    CHECK(on_kept.status == own.status);
    CHECK(on_kept.cells == own.cells);
    CHECK(on_kept.key_nodes == own.key_nodes);
    CHECK(on_kept.gap_pct == own.gap_pct);
    CHECK(on_kept.flown == own.flown);
    CHECK(on_kept.reason == own.reason);
  }
}

TEST_CASE("a replan answer under the mission's deadline carries its certified gap", "[planner_dds][conversions]") {
  Mission m = small_mission(10);
  CHECK(m.replan_deadline_ms == planner::kDefaultReplanDeadlineMs);
  const Grid& g = m.scenario.map.grid();
  ReplanSample s;
  s.r->mission_id = m.mission_id;
  s.r->request_id = 4;
  s.r->from_m = {g.center({1, 1}).x, g.center({1, 1}).y};
  s.r->avoid._length = 1;
  s.r->avoid._buffer[0] = {1, 0, {g.center({3, 5}).x, g.center({3, 5}).y}, 400.0};
  s.r->inflation_m = 50.0;
  auto replan = replan_from_request(*s.r);
  REQUIRE(replan);
  const auto exact = planner::replan_around(m.scenario.map, m.scenario.cost_model(), replan->from_m, m.scenario.goal,
                                            replan->avoid, 50.0, planner::exact_planner(), 14);
  REQUIRE_FALSE(exact.plan.cells.empty());
  const double optimum = path_metrics(m.scenario.map, m.scenario.cost_model(), exact.plan.cells).cost.cost;

  // The default 50 ms: whether the run finished or the deadline cut it, a valid path and its gap.
  const Answer a = answer_replan(m, *replan);
  REQUIRE(a.status == AnswerStatus::ok);
  REQUIRE(a.gap_pct);
  CHECK(*a.gap_pct >= 0.0);
  const double f = path_metrics(m.scenario.map, m.scenario.cost_model(), a.cells).cost.cost;
  CHECK(std::abs(*a.gap_pct - 100.0 * (f - optimum) / optimum) <= 1e-6);

  // A deadline that passes before the colony's first iteration: the exact path, gap 0.
  m.replan_deadline_ms = 1e-6;
  const Answer late = answer_replan(m, *replan);
  REQUIRE(late.status == AnswerStatus::ok);
  CHECK(late.deadline_hit);
  CHECK(late.cells == exact.plan.cells);
  CHECK(late.gap_pct == 0.0);
}

TEST_CASE("a cancelled run is marked and carries no path", "[planner_dds][conversions]") {
  const Mission m = small_mission(1);
  std::atomic<bool> cancel{true};
  const Answer a = answer_mission(m, &cancel);
  CHECK(a.cancelled);
  CHECK(a.cells.empty());
}

TEST_CASE("a fleet's mission is answered with that vehicle's plan of plan_fleet, its seed the member's", "[planner][adapter][fleet]") {
  const char* fleet_yaml = R"(name: two
grid:
  rows: 8
  cols: 10
  spacing_m: 1000
  obstacles: [[2, 3], [3, 3], [4, 3], [4, 4], [5, 6], [6, 6]]
vehicles:
  - {id: 4, start: [0, 0], goal: [7, 9]}
  - {id: 9, start: [7, 0], goal: [0, 9], launch_s: 20}
fleet:
  separation_m: 200
uav:
  v_max_mps: 40
)";
  const auto mission_of = [&](std::uint32_t vehicle) {
    Sample<hexnav_msg_MissionRequest> r;
    r->vehicle_id = vehicle;
    r->mission_id = 11;
    r->seed = 5;
    r->algorithm = hexnav_msg_ALGO_EXACT;
    set_scenario_text(*r, fleet_yaml, "two.yaml");
    auto m = mission_from_request(*r);
    REQUIRE(m);
    return std::move(*m);
  };
  const Mission a = mission_of(4), b = mission_of(9);
  REQUIRE(a.is_fleet());
  REQUIRE(b.fleet.size() == 2);
  CHECK(a.fleet_index == 0);
  CHECK(b.fleet_index == 1);
  CHECK(b.fleet[1].launch_s == 20.0);
  CHECK(b.fleet_options.separation_m == 200.0);
  CHECK(b.fleet_options.speed_mps == 40.0);
  CHECK(b.scenario.start == Cell{7, 0});
  CHECK(a.plan_seed() == 5);
  CHECK(b.plan_seed() == planner::member_seed(5, 1));

  // The reference: plan_fleet as hexnav fly calls it.
  const auto whole = parse_scenario(fleet_yaml, "two.yaml");
  REQUIRE(whole);
  const planner::FleetPlan ref =
      planner::plan_fleet(whole->map, whole->cost_model(), a.fleet, a.fleet_options, planner_for(Algorithm::exact), 5);
  for (const Mission* m : {&b, &a}) {  // vehicle 9 first: whichever asks first plans the fleet
    const Answer ans = answer_mission(*m);
    INFO(m->vehicle_id);
    REQUIRE(ans.status == AnswerStatus::ok);
    CHECK(ans.cells == ref.plans[m->fleet_index].cells);
    CHECK(ans.seed == m->plan_seed());
  }
  // A lone vehicle's mission is not a fleet's.
  CHECK_FALSE(small_mission(1).is_fleet());
}
