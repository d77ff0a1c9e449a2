// The planner service (PlannerService) over DDS: each rule of docs/dds.md#rules-the-services-follow
// has its own case (missions, durable answers, bad input, replans, restarts, superseding missions).
// The executable, its vehicle slots, anytime replans and the kept graph: planner_service_limits_test.cpp.
#include "planner_service_test_support.hpp"

#include <catch2/catch.hpp>

using namespace hexnav;
using namespace hexnav::dds;
using namespace hexnav::planner::adapter;
using namespace hexnav::planner::service_test;
using namespace std::chrono_literals;

TEST_CASE("a mission's fields get plan 1, the core planner's path with the mission's seed", "[planner_dds][service]") {
  Bus bus(kDomainBase + 0);
  PlannerService service(options_for(bus));
  const Scenario terrain = library("terrain-20.yaml");
  const Scenario utrap = library("u-trap-20.yaml");

  Sample<hexnav_msg_MissionRequest> icaco, fields, caco;
  mission_fields(icaco, 1, 11, 42, terrain);
  mission_fields(fields, 2, 21, 5, terrain, hexnav_msg_ALGO_EXACT);
  mission_fields(caco, 3, 31, 9, utrap, hexnav_msg_ALGO_CACO);
  bus.send(*icaco);
  bus.send(*fields);
  bus.send(*caco);

  const auto p1 = bus.wait_plan(1, 11, 1);
  REQUIRE(p1);
  CHECK(p1->status == hexnav_msg_PLAN_OK);
  CHECK(p1->algorithm == "icaco");
  CHECK(p1->seed == 42);
  CHECK(p1->cells == planner::icaco_planner()(terrain.map, terrain.cost_model(), terrain.start, terrain.goal, 42).cells);
  check_key_nodes(*p1, terrain.map.grid());
  const PathMetrics pm = path_metrics(terrain.map, terrain.cost_model(), p1->cells);
  CHECK(p1->cost == pm.cost.cost);
  CHECK(p1->length_km == pm.cost.length_km);
  CHECK(p1->threat_cost == pm.cost.threat);
  CHECK(p1->turns == pm.turns);
  CHECK(p1->reason.empty());

  const auto p2 = bus.wait_plan(2, 21, 1);
  REQUIRE(p2);
  CHECK(p2->status == hexnav_msg_PLAN_OK);
  CHECK(p2->algorithm == "exact");
  CHECK(p2->cells == planner::exact_planner()(terrain.map, terrain.cost_model(), terrain.start, terrain.goal, 5).cells);
  check_key_nodes(*p2, terrain.map.grid());

  const auto p3 = bus.wait_plan(3, 31, 1);
  REQUIRE(p3);
  CHECK(p3->algorithm == "caco");
  CHECK(p3->seed == 9);
  CHECK(p3->cells == planner::caco_planner()(utrap.map, utrap.cost_model(), utrap.start, utrap.goal, 9).cells);
  check_key_nodes(*p3, utrap.map.grid());

  const auto st = bus.wait_status([](const StatusRecord& s) { return s.missions == 3 && s.state == hexnav_msg_PLANNER_READY; });
  REQUIRE(st);
  CHECK(st->planner_id == 4);
  CHECK(st->rejected == 0);

  // The same mission re-sent is not planned again.
  bus.send(*icaco);
  bus.poll(300ms);
  CHECK(service.counters().answers == 3);
}

TEST_CASE("a reader that joins after the answer still gets the path (durable)", "[planner_dds][service]") {
  Bus bus(kDomainBase + 1);
  PlannerService service(options_for(bus));
  const Scenario s = library("terrain-20.yaml");
  Sample<hexnav_msg_MissionRequest> m;
  mission_fields(m, 1, 5, 77, s, hexnav_msg_ALGO_EXACT);
  bus.send(*m);
  const auto first = bus.wait_plan(1, 5, 1);
  REQUIRE(first);

  Participant late(bus.id());
  Topic<hexnav_msg_GlobalPath> topic(late, profile::global_path());
  Reader<hexnav_msg_GlobalPath> reader(late, topic, profile::global_path());
  WaitSet ws(late);
  ws.attach(reader.data_condition(), 1);
  REQUIRE(ws.wait(DDS_SECS(10)) > 0);
  REQUIRE(reader.take_latest() == 1);
  const PathRecord got = record_of(reader.latest());
  CHECK(got.mission_id == 5);
  CHECK(got.plan_id == 1);
  CHECK(got.cells == first->cells);
  CHECK(got.key_nodes_m.size() == first->key_nodes_m.size());

  // PlannerStatus is durable too.
  Topic<hexnav_msg_PlannerStatus> st_topic(late, profile::planner_status());
  Reader<hexnav_msg_PlannerStatus> st_reader(late, st_topic, profile::planner_status());
  WaitSet ws2(late);
  ws2.attach(st_reader.data_condition(), 1);
  REQUIRE(ws2.wait(DDS_SECS(10)) > 0);
  REQUIRE(st_reader.take_latest() >= 1);
  CHECK(st_reader.latest().planner_id == 4);
  CHECK(st_reader.latest().missions == 1);
}

TEST_CASE("bad missions are rejected naming the field, counted, and the next good one is answered", "[planner_dds][service]") {
  Bus bus(kDomainBase + 2);
  LogCapture log;
  PlannerService service(options_for(bus, &log));
  const Scenario s = library("terrain-20.yaml");

  struct Case {
    std::uint64_t mission_id;
    std::function<void(Sample<hexnav_msg_MissionRequest>&)> make;
    std::string reason;
  };
  const std::vector<Case> cases{
      {1, [&](auto& r) { mission_fields(r, 1, 1, 1, s); r->start = {40, 2}; }, "mission_request(vehicle 1, mission 1).start: [40, 2] is off the grid"},
      {2, [&](auto& r) { mission_fields(r, 1, 2, 1, s); r->spacing_m = std::nan(""); }, "mission_request(vehicle 1, mission 2).spacing_m: must be finite and > 0"},
      {3, [&](auto& r) {
         Scenario walled = s;
         for (int col = 0; col < walled.map.grid().cols(); ++col) walled.map.set_obstacle({10, col});
         mission_fields(r, 1, 3, 1, walled);
       }, "mission_request(vehicle 1, mission 3).goal: [19, 19] cannot be reached from the start"},
      {0, [&](auto& r) { mission_fields(r, 1, 0, 1, s); }, "mission_request(vehicle 1, mission 0): mission_id must be > 0"},
      {4, [&](auto& r) { mission_fields(r, 1, 4, 1, s); r->rows = 1; }, "mission_request(vehicle 1, mission 4).rows: must be in 2..4096, got 1"},
      {5, [&](auto& r) { mission_fields(r, 1, 5, 1, s); r->replan_deadline_ms = std::nan(""); },
       "mission_request(vehicle 1, mission 5).replan_deadline_ms: must be finite and <= 3.6e6 ms (0: the planner's default, < 0: none), got nan"},
  };
  std::uint64_t rejected = 0;
  for (const Case& c : cases) {
    Sample<hexnav_msg_MissionRequest> r;
    c.make(r);
    bus.send(*r);
    const auto p = bus.wait_path([&](const PathRecord& x) { return x.mission_id == c.mission_id && x.status == hexnav_msg_PLAN_REJECTED; });
    REQUIRE(p);
    CHECK(p->plan_id == 1);
    CHECK_THAT(p->reason, Catch::StartsWith(c.reason));
    CHECK(p->cells.empty());
    ++rejected;
    const auto st = bus.wait_status([&](const StatusRecord& x) { return x.rejected == rejected; });
    REQUIRE(st);
    CHECK_THAT(st->last_error, Catch::StartsWith(c.reason));
    CHECK(st->state == hexnav_msg_PLANNER_FAILED);
    CHECK(log.error_contains("rejected " + c.reason));
  }
  CHECK(service.counters().missions == 0);

  Sample<hexnav_msg_MissionRequest> good;
  mission_fields(good, 1, 9, 3, s);
  bus.send(*good);
  const auto p = bus.wait_plan(1, 9, 1);
  REQUIRE(p);
  CHECK(p->status == hexnav_msg_PLAN_OK);
  CHECK(p->cells == planner::icaco_planner()(s.map, s.cost_model(), s.start, s.goal, 3).cells);
  const auto st = bus.wait_status([](const StatusRecord& x) { return x.missions == 1 && x.state == hexnav_msg_PLANNER_READY; });
  REQUIRE(st);
  CHECK(st->rejected == 6);
}

TEST_CASE("replan requests get plan 1 + k: around the disks, no path or rejected, another mission's goes unanswered", "[planner_dds][service]") {
  Bus bus(kDomainBase + 3);
  LogCapture log;
  PlannerService service(options_for(bus, &log));
  const Scenario s = library("terrain-20.yaml");
  const Grid& g = s.map.grid();
  Sample<hexnav_msg_MissionRequest> m;
  mission_fields(m, 1, 7, 100, library("terrain-20.yaml"));
  bus.send(*m);
  const auto plan1 = bus.wait_plan(1, 7, 1);
  REQUIRE(plan1);
  REQUIRE(plan1->status == hexnav_msg_PLAN_OK);

  SECTION("disks over the next key node: a new path from the vehicle's cell, seed + k") {
    const Blocked b = block_next_key_node(*plan1, g, s.goal);
    Sample<hexnav_msg_ReplanRequest> r;
    replan_request(r, 1, 7, 1, b.from_m, b.avoid, 50.0);
    bus.send(*r);
    const auto p = bus.wait_plan(1, 7, 2);
    REQUIRE(p);
    CHECK(p->status == hexnav_msg_PLAN_OK);
    CHECK(p->seed == 101);
    CHECK(p->algorithm == "icaco");
    const auto want = planner::replan_around(s.map, s.cost_model(), b.from_m, s.goal, keepouts(b.avoid), 50.0, planner::icaco_planner(), 101);
    REQUIRE_FALSE(want.plan.cells.empty());
    CHECK(p->cells == want.plan.cells);
    CHECK(p->cells.front() == plan1->cells[1]);
    CHECK(std::find(p->cells.begin(), p->cells.end(), b.covered) == p->cells.end());
    check_key_nodes(*p, g, true);
    CHECK(p->key_node_cells == want.key_nodes);
    const PathMetrics pm = path_metrics(s.map, s.cost_model(), p->cells);
    CHECK(p->cost == pm.cost.cost);
    CHECK(p->turns == pm.turns);
    const auto st = bus.wait_status([](const StatusRecord& x) { return x.replans == 1 && x.plan_id == 2; });
    REQUIRE(st);
    CHECK(st->state == hexnav_msg_PLANNER_READY);
  }

  SECTION("disks that cut every way: PLAN_NO_PATH with the planner's message") {
    Sample<hexnav_msg_ReplanRequest> r;
    const Vec2 from = g.center(plan1->cells[1]);
    // A ring of six overlapping 1100 m disks 2 km around the vehicle (a disk the vehicle is
    // inside keeps only its distance, so the ring must not contain it).
    std::vector<Disk> ring;
    for (int k = 0; k < 6; ++k) {
      const double a = k * 3.14159265358979 / 3.0;
      ring.push_back({from + Vec2{2000.0 * std::cos(a), 2000.0 * std::sin(a)}, 1100.0});
    }
    replan_request(r, 1, 7, 1, from, ring, 0.0);
    bus.send(*r);
    const auto p = bus.wait_plan(1, 7, 2);
    REQUIRE(p);
    CHECK(p->status == hexnav_msg_PLAN_NO_PATH);
    CHECK(p->reason == "the known pop-ups cut every way to the goal");
    CHECK(p->cells.empty());
    CHECK(p->key_nodes_m.empty());
    const auto st = bus.wait_status([](const StatusRecord& x) { return x.no_path == 1; });
    REQUIRE(st);
    CHECK(st->state == hexnav_msg_PLANNER_FAILED);
    CHECK(st->replans == 1);
    CHECK_THAT(st->last_error, Catch::Contains("cut every way"));
  }

  SECTION("a NaN or out-of-range field: PLAN_REJECTED naming it; then a good request is still answered") {
    Sample<hexnav_msg_ReplanRequest> r;
    const Vec2 from = g.center(plan1->cells[1]);
    replan_request(r, 1, 7, 1, from, {{{5000, 5000}, 500.0}, {{9000, 9000}, std::nan("")}}, 10.0);
    bus.send(*r);
    auto p = bus.wait_plan(1, 7, 2);
    REQUIRE(p);
    CHECK(p->status == hexnav_msg_PLAN_REJECTED);
    CHECK(p->reason == "replan_request(vehicle 1, mission 7, request 1).avoid[1].radius_m: must be in (0, 1e6], got nan");
    REQUIRE(bus.wait_status([](const StatusRecord& x) { return x.rejected == 1; }));
    CHECK(log.error_contains("rejected replan_request(vehicle 1, mission 7, request 1).avoid[1].radius_m"));

    replan_request(r, 1, 7, 2, from, {{{5000, 5000}, 500.0}}, INFINITY);
    bus.send(*r);
    p = bus.wait_plan(1, 7, 3);
    REQUIRE(p);
    CHECK(p->status == hexnav_msg_PLAN_REJECTED);
    CHECK_THAT(p->reason, Catch::StartsWith("replan_request(vehicle 1, mission 7, request 2).inflation_m: must be finite and >= 0"));

    replan_request(r, 1, 7, 3, from, {{{5000, 5000}, 500.0}}, 10.0);
    bus.send(*r);
    p = bus.wait_plan(1, 7, 4);
    REQUIRE(p);
    CHECK(p->status == hexnav_msg_PLAN_OK);
    CHECK(p->seed == 103);
  }

  SECTION("a replan for another mission is rejected without touching the current mission's path") {
    Sample<hexnav_msg_ReplanRequest> r;
    const Vec2 from = g.center(plan1->cells[1]);
    replan_request(r, 1, 6, 1, from, {}, 0.0);
    bus.send(*r);
    const auto st = bus.wait_status([](const StatusRecord& x) { return x.rejected == 1; });
    REQUIRE(st);
    CHECK(st->last_error == "replan_request(vehicle 1, mission 6, request 1).mission_id: 6 is not the vehicle's current mission 7");
    bus.poll(300ms);
    CHECK(bus.paths.size() == 1);  // plan 1 only: nothing was written over it
    CHECK(service.counters().answers == 1);

    // The current mission goes on.
    replan_request(r, 1, 7, 1, from, {}, 0.0);
    bus.send(*r);
    const auto p = bus.wait_plan(1, 7, 2);
    REQUIRE(p);
    CHECK(p->status == hexnav_msg_PLAN_OK);
  }
}

TEST_CASE("a restarted planner answers the latest replan again, the same path, with no new request", "[planner_dds][service]") {
  Bus bus(kDomainBase + 4);
  const Scenario s = library("terrain-20.yaml");
  Sample<hexnav_msg_MissionRequest> m;
  mission_fields(m, 1, 3, 8, s);
  PathRecord before;
  {
    PlannerService first(options_for(bus));
    bus.send(*m);
    const auto plan1 = bus.wait_plan(1, 3, 1);
    REQUIRE(plan1);
    const Blocked b = block_next_key_node(*plan1, s.map.grid(), s.goal);
    Sample<hexnav_msg_ReplanRequest> r;
    replan_request(r, 1, 3, 2, b.from_m, b.avoid, 25.0);
    bus.send(*r);
    const auto p = bus.wait_plan(1, 3, 3);
    REQUIRE(p);
    REQUIRE(p->status == hexnav_msg_PLAN_OK);
    before = *p;
  }
  // The old planner is gone: wait until its status writer has left, then forget what it said.
  for (int i = 0; i < 200 && bus.planner_writers() > 0; ++i) bus.poll(50ms);
  REQUIRE(bus.planner_writers() == 0);
  for (int i = 0; i < 100 && bus.path_instance_states.empty(); ++i) bus.poll(50ms);
  // A stopping planner leaves the path without writers; it does not withdraw (dispose) it.
  REQUIRE_FALSE(bus.path_instance_states.empty());
  CHECK(bus.path_instance_states.back() == DDS_IST_NOT_ALIVE_NO_WRITERS);
  CHECK(std::count(bus.path_instance_states.begin(), bus.path_instance_states.end(), DDS_IST_NOT_ALIVE_DISPOSED) == 0);
  bus.paths.clear();
  bus.statuses.clear();

  PlannerService second(options_for(bus));
  const auto again = bus.wait_plan(1, 3, 3);
  REQUIRE(again);
  CHECK(again->status == hexnav_msg_PLAN_OK);
  CHECK(again->seed == 10);
  CHECK(again->cells == before.cells);
  CHECK(again->key_nodes_m.size() == before.key_nodes_m.size());
  CHECK(again->cost == before.cost);
  const auto st = bus.wait_status([](const StatusRecord& x) { return x.replans == 1 && x.missions == 1; });
  REQUIRE(st);
  CHECK(st->rejected == 0);
}

TEST_CASE("a replan that arrives before its mission is kept and answered when the mission comes", "[planner_dds][service]") {
  Bus bus(kDomainBase + 7);
  LogCapture log;
  PlannerService service(options_for(bus, &log));
  const Scenario s = library("terrain-20.yaml");
  const Grid& g = s.map.grid();
  // Where a vehicle flying mission 5 would be after a few cells of its plan 1.
  const auto plan1 = planner::icaco_planner()(s.map, s.cost_model(), s.start, s.goal, 30);
  REQUIRE(plan1.cells.size() > 4);
  const Vec2 from = g.center(plan1.cells[2]);
  const std::vector<Disk> avoid{{g.center(plan1.cells[4]), 400.0}};

  // Another mission's replan held first is rejected once the mission turns out different.
  Sample<hexnav_msg_ReplanRequest> other;
  replan_request(other, 2, 4, 1, from, avoid, 0.0);
  bus.send(*other);

  Sample<hexnav_msg_ReplanRequest> r;
  replan_request(r, 1, 5, 3, from, avoid, 0.0);
  bus.send(*r);
  bus.poll(300ms);
  CHECK(bus.paths.empty());

  Sample<hexnav_msg_MissionRequest> m;
  mission_fields(m, 1, 5, 30, s);
  bus.send(*m);
  const auto p = bus.wait_plan(1, 5, 4);
  REQUIRE(p);
  CHECK(p->status == hexnav_msg_PLAN_OK);
  CHECK(p->seed == 33);
  CHECK(p->cells == planner::replan_around(s.map, s.cost_model(), from, s.goal, keepouts(avoid), 0.0, planner::icaco_planner(), 33).plan.cells);
  // Plan 1 was owed no more: the executive already flew it.
  bus.poll(200ms);
  CHECK(std::none_of(bus.paths.begin(), bus.paths.end(), [](const PathRecord& x) { return x.plan_id == 1; }));

  Sample<hexnav_msg_MissionRequest> m2;
  mission_fields(m2, 2, 9, 1, s, hexnav_msg_ALGO_EXACT);
  bus.send(*m2);
  REQUIRE(bus.wait_plan(2, 9, 1));
  CHECK(log.error_contains("replan_request(vehicle 2, mission 4, request 1).mission_id: 4 is not the vehicle's current mission 9"));
}

TEST_CASE("stop() is clean while a plan is running", "[planner_dds][service]") {
  Bus bus(kDomainBase + 5);
  // A big open map: ICACO takes seconds on it, so the stop comes while it plans.
  Scenario big;
  big.map = Map(Grid(Layout::hex, 200, 200, 1000.0));
  big.start = {0, 0};
  big.goal = {199, 199};
  big.name = "open-200";
  Sample<hexnav_msg_MissionRequest> m;
  mission_fields(m, 1, 1, 1, big);
  auto service = std::make_unique<PlannerService>(options_for(bus));
  bus.send(*m);
  REQUIRE(bus.wait_status([](const StatusRecord& x) { return x.state == hexnav_msg_PLANNER_PLANNING; }));
  service->stop();
  service->stop();  // idempotent
  CHECK(service->counters().missions == 1);
  service.reset();
  for (int i = 0; i < 200 && bus.planner_writers() > 0; ++i) bus.poll(50ms);
  CHECK(bus.planner_writers() == 0);
}

TEST_CASE("a newer mission supersedes the one being planned", "[planner_dds][service]") {
  Bus bus(kDomainBase + 8);
  PlannerService service(options_for(bus));
  Scenario big;
  big.map = Map(Grid(Layout::hex, 200, 200, 1000.0));
  big.start = {0, 0};
  big.goal = {199, 199};
  Sample<hexnav_msg_MissionRequest> slow;
  mission_fields(slow, 1, 1, 1, big);
  bus.send(*slow);
  REQUIRE(bus.wait_status([](const StatusRecord& x) { return x.state == hexnav_msg_PLANNER_PLANNING; }));
  const Scenario s = library("terrain-20.yaml");
  Sample<hexnav_msg_MissionRequest> next;
  mission_fields(next, 1, 2, 4, s);
  bus.send(*next);
  const auto p = bus.wait_plan(1, 2, 1);
  REQUIRE(p);
  CHECK(p->cells == planner::icaco_planner()(s.map, s.cost_model(), s.start, s.goal, 4).cells);
  // The durable path is the new mission's, whatever the old run did.
  bus.poll(300ms);
  CHECK(bus.paths.back().mission_id == 2);
}
