// The planner service's executable and its limits over DDS: hexnav-mission-planner serving and
// exiting, at most max_vehicles slots, a replan's deadline and certificate, the graph kept per mission.
#include "planner_service_test_support.hpp"

#include <catch2/catch.hpp>

using namespace hexnav;
using namespace hexnav::dds;
using namespace hexnav::planner::adapter;
using namespace hexnav::planner::service_test;
using namespace std::chrono_literals;

TEST_CASE("the hexnav-mission-planner executable serves a mission and exits cleanly", "[planner_dds][cli]") {
  const std::filesystem::path exe = HEXNAV_MISSION_PLANNER_PATH;
  test::TempDir dir;
  // Plain, asked for (the planner refuses to run without credentials otherwise: docs/security.md#fail-closed).
  const std::map<std::string, std::string> env{{"CYCLONEDDS_URI", "file://" + (source_dir() / "deploy/cyclonedds-loopback.xml").string()},
                                               {"HEXNAV_PLAIN", "1"}};

  SECTION("bad command lines exit 2, --help 0") {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"--status-period", "0"}, {"--domain", "999"}, {"--bogus"}, {"--exit-after", "-1"}}) {
      test::Process p(exe, args, dir / "bad.log", env);
      CHECK(p.wait_exit(10s) == std::optional<int>(2));
    }
    test::Process help(exe, {"--help"}, dir / "help.log", env);
    CHECK(help.wait_exit(10s) == std::optional<int>(0));
    CHECK_THAT(help.log(), Catch::Contains("--planner-id"));
  }

  SECTION("a mission over DDS, the log lines, SIGTERM -> 0") {
    Bus bus(kDomainBase + 6);
    test::Process p(exe, {"--domain", std::to_string(kDomainBase + 6), "--planner-id", "9", "--status-period", "0.2"}, dir / "run.log", env);
    REQUIRE(p.wait_for_log("planner 9", 10s));
    const Scenario s = library("terrain-20.yaml");
    Sample<hexnav_msg_MissionRequest> m;
    mission_fields(m, 1, 12, 2, s);
    bus.send(*m);
    const auto path = bus.wait_plan(1, 12, 1);
    REQUIRE(path);
    CHECK(path->cells == planner::icaco_planner()(s.map, s.cost_model(), s.start, s.goal, 2).cells);
    REQUIRE(bus.wait_status([](const StatusRecord& x) { return x.planner_id == 9 && x.missions == 1; }));
    REQUIRE(p.wait_for_log("global_path(vehicle 1, mission 12, plan 1): PLAN_OK", 10s));
    CHECK_THAT(p.log(), Catch::Contains("mission_request(vehicle 1, mission 12): received"));
    CHECK_THAT(p.log(), Catch::Contains("DDS config file://"));
    CHECK(p.stop(10s) == std::optional<int>(0));
    CHECK_THAT(p.log(), Catch::Contains("SIGTERM, stopping"));
  }

  SECTION("--exit-after ends the run with 0") {
    test::Process p(exe, {"--domain", std::to_string(kDomainBase + 9), "--exit-after", "0.5", "--quiet"}, dir / "timed.log", env);
    CHECK(p.wait_exit(20s) == std::optional<int>(0));
    CHECK_THAT(p.log(), Catch::Contains("--exit-after reached"));
  }
}

// Waits (bounded) until pred holds of the service's counters.
bool counters_reach(const PlannerService& service, const std::function<bool(const PlannerCounters&)>& pred) {
  const auto end = std::chrono::steady_clock::now() + kTimeout;
  while (!pred(service.counters())) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

TEST_CASE("the planner serves at most max_vehicles: beyond, a rejection naming the limit and no state, and a mission's end frees its slot", "[planner_dds][service][slots]") {
  Bus bus(185);
  LogCapture log;
  PlannerServiceOptions o = options_for(bus, &log);
  o.max_vehicles = 2;
  PlannerService service(o);
  const Scenario utrap = library("u-trap-20.yaml");
  Sample<hexnav_msg_MissionRequest> m1, m2, m3, m4;
  mission_fields(m1, 1, 11, 1, utrap, hexnav_msg_ALGO_EXACT);
  mission_fields(m2, 2, 21, 1, utrap, hexnav_msg_ALGO_EXACT);
  mission_fields(m3, 3, 31, 1, utrap, hexnav_msg_ALGO_EXACT);
  mission_fields(m4, 4, 41, 1, utrap, hexnav_msg_ALGO_EXACT);
  bus.send(*m1);
  bus.send(*m2);
  REQUIRE(bus.wait_plan(1, 11, 1));
  REQUIRE(bus.wait_plan(2, 21, 1));

  // A third vehicle: PLAN_REJECTED naming the limit, counted, no slot.
  bus.send(*m3);
  const auto r3 = bus.wait_plan(3, 31, 1);
  REQUIRE(r3);
  CHECK(r3->status == hexnav_msg_PLAN_REJECTED);
  CHECK(r3->reason.find("at most 2 vehicles (max_vehicles)") != std::string::npos);
  const auto st = bus.wait_status([](const StatusRecord& s) { return s.last_error.find("max_vehicles") != std::string::npos; });
  REQUIRE(st);
  CHECK(st->rejected >= 1);
  // A replan request of a fourth vehicle: the same, as plan 1 + request_id.
  Sample<hexnav_msg_ReplanRequest> rp;
  replan_request(rp, 4, 41, 1, {1500.0, 866.0}, {{{5000.0, 5000.0}, 300.0}}, 100.0);
  bus.send(*rp);
  const auto r4 = bus.wait_plan(4, 41, 2);
  REQUIRE(r4);
  CHECK(r4->status == hexnav_msg_PLAN_REJECTED);
  CHECK(r4->reason.find("max_vehicles") != std::string::npos);
  CHECK(counters_reach(service, [](const PlannerCounters& c) { return c.full == 2 && c.slots == 2; }));
  CHECK(log.error_contains("at most 2 vehicles"));

  // Vehicle 1's mission disposed (it ended), vehicle 2's writer unregistered: both slots freed.
  bus.dispose(*m1);
  REQUIRE(counters_reach(service, [](const PlannerCounters& c) { return c.freed == 1 && c.slots == 1; }));
  bus.send(*m3);
  const auto ok3 = bus.wait_path([](const PathRecord& p) { return p.vehicle_id == 3 && p.plan_id == 1 && p.status == hexnav_msg_PLAN_OK; });
  REQUIRE(ok3);
  bus.unregister(*m2);
  REQUIRE(counters_reach(service, [](const PlannerCounters& c) { return c.freed == 2 && c.slots == 1; }));
  bus.send(*m4);
  REQUIRE(bus.wait_path([](const PathRecord& p) { return p.vehicle_id == 4 && p.plan_id == 1 && p.status == hexnav_msg_PLAN_OK; }));
  CHECK(service.counters().slots == 2);
}

TEST_CASE("a rejected replan request (request_id 0) creates no state", "[planner_dds][service][slots]") {
  Bus bus(186);
  PlannerService service(options_for(bus));
  Sample<hexnav_msg_ReplanRequest> rp;
  replan_request(rp, 7, 71, 0, {1500.0, 866.0}, {}, 100.0);
  bus.send(*rp);
  REQUIRE(counters_reach(service, [](const PlannerCounters& c) { return c.rejected == 1; }));
  CHECK(service.counters().slots == 0);
}

// Domain 207: the planner's cases took 10..19.
TEST_CASE("a mission's own replan_deadline_ms budgets its replans, and every answer carries its certificate", "[planner_dds][service][anytime]") {
  Bus bus(207);
  // The service's default: no deadline (options_for). A mission's own budget overrides it; one
  // that passes before any ant walks makes the replan the exact path, deadline_hit
  // (docs/mission-planner.md#anytime-replans). (-1 over a default: conversions_test.cpp.)
  PlannerService service(options_for(bus));
  const Scenario s = library("terrain-20.yaml");
  const Grid& g = s.map.grid();

  // Vehicle 1 leaves the field 0 (the service's default), vehicle 2 asks for 1e-6 ms, vehicle 3
  // for an hour (the run ends at the certified optimum long before), vehicle 4 flies CACO.
  const std::vector<double> budgets{0.0, 1e-6, 3.6e6, 0.0};
  for (std::uint32_t v = 1; v <= 4; ++v) {
    Sample<hexnav_msg_MissionRequest> m;
    mission_fields(m, v, 70 + v, 100, s, v == 4 ? hexnav_msg_ALGO_CACO : hexnav_msg_ALGO_ICACO);
    m->replan_deadline_ms = budgets[v - 1];
    bus.send(*m);
  }
  std::vector<PathRecord> plan1;
  for (std::uint32_t v = 1; v <= 4; ++v) {
    const auto p = bus.wait_plan(v, 70 + v, 1);
    REQUIRE(p);
    REQUIRE(p->status == hexnav_msg_PLAN_OK);
    CHECK_FALSE(p->deadline_hit);  // the initial plan has no deadline, whatever the mission's budget
    plan1.push_back(*p);
  }
  // Plan 1 by ICACO: certified against the exact optimum; by CACO: no certificate (-1).
  const double optimum1 = path_metrics(s.map, s.cost_model(), planner::exact_planner()(s.map, s.cost_model(), s.start, s.goal, 0).cells).cost.cost;
  for (int i = 0; i < 3; ++i) {
    INFO("vehicle " << i + 1);
    CHECK(plan1[i].cells == plan1[0].cells);
    CHECK(std::abs(plan1[i].optimum_cost - optimum1) <= 1e-6 * optimum1);
    CHECK(plan1[i].gap_pct >= 0.0);
    CHECK(std::abs(plan1[i].gap_pct - 100.0 * (plan1[i].cost - optimum1) / optimum1) <= 1e-6);
  }
  CHECK(plan1[3].algorithm == "caco");
  CHECK(plan1[3].optimum_cost == -1.0);
  CHECK(plan1[3].gap_pct == -1.0);

  // The same replan for each of the ICACO missions (their plan 1 is the same path).
  const Blocked b = block_next_key_node(plan1[0], g, s.goal);
  for (std::uint32_t v = 1; v <= 3; ++v) {
    Sample<hexnav_msg_ReplanRequest> r;
    replan_request(r, v, 70 + v, 1, b.from_m, b.avoid, 50.0);
    bus.send(*r);
  }
  const auto exact = planner::replan_around(s.map, s.cost_model(), b.from_m, s.goal, keepouts(b.avoid), 50.0, planner::exact_planner(), 101);
  const auto full = planner::replan_around(s.map, s.cost_model(), b.from_m, s.goal, keepouts(b.avoid), 50.0, planner::icaco_planner(), 101);
  REQUIRE_FALSE(exact.plan.cells.empty());
  const double optimum = path_metrics(s.map, s.cost_model(), exact.plan.cells).cost.cost;

  const auto tiny = bus.wait_plan(2, 72, 2);
  REQUIRE(tiny);
  REQUIRE(tiny->status == hexnav_msg_PLAN_OK);
  CHECK(tiny->deadline_hit);  // its own 1e-6 ms: the exact path, gap 0
  CHECK(tiny->cells == exact.plan.cells);
  CHECK(tiny->gap_pct == 0.0);
  CHECK(std::abs(tiny->optimum_cost - optimum) <= 1e-6 * optimum);

  for (std::uint32_t v : {1u, 3u}) {
    INFO("vehicle " << v);
    const auto p = bus.wait_plan(v, 70 + v, 2);
    REQUIRE(p);
    REQUIRE(p->status == hexnav_msg_PLAN_OK);
    CHECK_FALSE(p->deadline_hit);
    CHECK(p->cells == full.plan.cells);  // the run without a deadline
    CHECK(p->gap_pct >= 0.0);
    CHECK(std::abs(p->gap_pct - 100.0 * (p->cost - optimum) / optimum) <= 1e-6);
    CHECK(std::abs(p->optimum_cost - optimum) <= 1e-6 * optimum);
  }
}

TEST_CASE("a new mission's replans plan on its own map and threats, not on the graph kept for the one before", "[planner_dds][service][graph]") {
  // The service keeps each mission's cell graph for its replans (mission_graph); a new mission
  // request for the vehicle, here another map with other threats, gets its own.
  Bus bus(198);
  PlannerService service(options_for(bus));
  std::uint64_t mission_id = 7;
  for (const char* file : {"terrain-20.yaml", "u-trap-20.yaml"}) {
    INFO(file);
    const Scenario s = library(file);
    const Grid& g = s.map.grid();
    Sample<hexnav_msg_MissionRequest> m;
    mission_fields(m, 1, mission_id, 100, library(file));
    bus.send(*m);
    const auto plan1 = bus.wait_plan(1, mission_id, 1);
    REQUIRE(plan1);
    REQUIRE(plan1->status == hexnav_msg_PLAN_OK);
    CHECK(plan1->cells == planner::icaco_planner()(s.map, s.cost_model(), s.start, s.goal, 100).cells);
    // Two replans of the mission, both on its kept graph.
    const Blocked b = block_next_key_node(*plan1, g, s.goal);
    for (std::uint32_t k = 1; k <= 2; ++k) {
      Sample<hexnav_msg_ReplanRequest> r;
      const double inflation = k == 1 ? 50.0 : 150.0;
      replan_request(r, 1, mission_id, k, b.from_m, b.avoid, inflation);
      bus.send(*r);
      const auto p = bus.wait_plan(1, mission_id, 1 + k);
      REQUIRE(p);
      const auto want = planner::replan_around(s.map, s.cost_model(), b.from_m, s.goal, keepouts(b.avoid), inflation,
                                               planner::icaco_planner(), 100 + k);
      CHECK(p->cells == want.plan.cells);
      CHECK(p->key_node_cells == want.key_nodes);
    }
    ++mission_id;
  }
}
