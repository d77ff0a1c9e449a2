// Over 500 lines on purpose: one test file per unit (PlannerService); each rule of
// docs/dds.md#rules-the-services-follow has its own case over DDS.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hexnav/common/path.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/mission_planner/adapter/planner_service.hpp"
#include "process.hpp"

using namespace hexnav;
using namespace hexnav::dds;
using namespace hexnav::planner::adapter;
using namespace std::chrono_literals;

namespace {

// The brief gives the planner's tests domains 10..19, one per case, so parallel runs never meet.
constexpr dds_domainid_t kDomainBase = 10;
// Generous: ICACO is quick on these maps, but a loaded CI machine is slow.
constexpr auto kTimeout = 60s;

std::filesystem::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? s : ".";
}

std::string library_yaml(const std::string& name) { return test::read_text(source_dir() / "sim/scenarios" / name); }

Scenario library(const std::string& name) {
  auto s = parse_scenario(library_yaml(name), name);
  REQUIRE(s);
  return std::move(*s);
}

// A GlobalPath as plain values, kept by the recorder.
struct PathRecord {
  std::uint32_t vehicle_id = 0;
  std::uint64_t mission_id = 0;
  std::uint32_t plan_id = 0;
  hexnav_msg_PlanStatus status = hexnav_msg_PLAN_OK;
  std::string reason;
  std::string algorithm;
  std::uint64_t seed = 0;
  double cost = 0.0;
  double length_km = 0.0;
  double threat_cost = 0.0;
  int turns = 0;
  double optimum_cost = 0.0;
  double gap_pct = 0.0;
  bool deadline_hit = false;
  std::vector<Cell> cells;
  std::vector<Cell> key_node_cells;
  std::vector<Vec2> key_nodes_m;
};

PathRecord record_of(const hexnav_msg_GlobalPath& p) {
  PathRecord r;
  r.vehicle_id = p.vehicle_id;
  r.mission_id = p.mission_id;
  r.plan_id = p.plan_id;
  r.status = p.status;
  r.reason = p.reason;
  r.algorithm = p.algorithm;
  r.seed = p.seed;
  r.cost = p.cost;
  r.length_km = p.length_km;
  r.threat_cost = p.threat_cost;
  r.turns = p.turns;
  r.optimum_cost = p.optimum_cost;
  r.gap_pct = p.gap_pct;
  r.deadline_hit = p.deadline_hit;
  for (std::uint32_t i = 0; i < p.cells._length; ++i) r.cells.push_back({p.cells._buffer[i].row, p.cells._buffer[i].col});
  for (std::uint32_t i = 0; i < p.key_node_cells._length; ++i)
    r.key_node_cells.push_back({p.key_node_cells._buffer[i].row, p.key_node_cells._buffer[i].col});
  for (std::uint32_t i = 0; i < p.key_nodes_m._length; ++i) r.key_nodes_m.push_back({p.key_nodes_m._buffer[i].x_m, p.key_nodes_m._buffer[i].y_m});
  return r;
}

struct StatusRecord {
  hexnav_msg_PlannerState state = hexnav_msg_PLANNER_IDLE;
  std::uint32_t planner_id = 0;
  std::uint64_t missions = 0, replans = 0, rejected = 0, no_path = 0;
  std::uint32_t plan_id = 0;
  std::string last_error;
};

// The test's side of the bus: the ground station and the executive (writers of missions and
// replan requests) and a recorder of every GlobalPath and PlannerStatus sample.
class Bus {
 public:
  explicit Bus(dds_domainid_t id)
      : domain_(id, loopback_config_xml()),
        p_(id),
        mission_topic_(p_, profile::mission_request()),
        replan_topic_(p_, profile::replan_request()),
        path_topic_(p_, profile::global_path()),
        status_topic_(p_, profile::planner_status()),
        missions_(p_, mission_topic_, profile::mission_request()),
        replans_(p_, replan_topic_, profile::replan_request()),
        paths_(p_, path_topic_, profile::global_path()),
        statuses_(p_, status_topic_, profile::planner_status()),
        ws_(p_) {
    ws_.attach(paths_.data_condition(), 1);
    ws_.attach(statuses_.data_condition(), 2);
  }

  dds_domainid_t id() const { return domain_.id(); }
  Participant& participant() { return p_; }

  void send(const hexnav_msg_MissionRequest& r) { REQUIRE(missions_.write(r) == DDS_RETCODE_OK); }
  void send(const hexnav_msg_ReplanRequest& r) { REQUIRE(replans_.write(r) == DDS_RETCODE_OK); }
  void dispose(const hexnav_msg_MissionRequest& key) { REQUIRE(missions_.dispose(key) == DDS_RETCODE_OK); }
  void unregister(const hexnav_msg_MissionRequest& key) { REQUIRE(missions_.unregister(key) == DDS_RETCODE_OK); }

  // Waits (bounded) for a recorded GlobalPath matching pred; the first one that does.
  std::optional<PathRecord> wait_path(const std::function<bool(const PathRecord&)>& pred, std::chrono::milliseconds timeout = kTimeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      for (const PathRecord& r : paths) {
        if (pred(r)) return r;
      }
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      poll(50ms);
    }
  }
  std::optional<PathRecord> wait_plan(std::uint32_t vehicle, std::uint64_t mission, std::uint32_t plan_id) {
    return wait_path([=](const PathRecord& r) { return r.vehicle_id == vehicle && r.mission_id == mission && r.plan_id == plan_id; });
  }
  std::optional<StatusRecord> wait_status(const std::function<bool(const StatusRecord&)>& pred, std::chrono::milliseconds timeout = kTimeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      for (const StatusRecord& r : statuses) {
        if (pred(r)) return r;
      }
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      poll(50ms);
    }
  }
  // Takes whatever arrives within d.
  void poll(std::chrono::milliseconds d) {
    ws_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(d).count());
    paths_.take_each([&](const hexnav_msg_GlobalPath& p, const dds_sample_info_t& info) {
      if (info.valid_data) paths.push_back(record_of(p));
      if (info.instance_state != DDS_IST_ALIVE) path_instance_states.push_back(info.instance_state);
    });
    statuses_.take_each([&](const hexnav_msg_PlannerStatus& s, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      statuses.push_back({s.state, s.planner_id, s.missions, s.replans, s.rejected, s.no_path, s.plan_id, s.last_error});
    });
  }
  int planner_writers() const { return statuses_.matched(); }

  std::vector<PathRecord> paths;
  std::vector<dds_instance_state_t> path_instance_states;  // not-alive states seen on global_path
  std::vector<StatusRecord> statuses;

 private:
  Domain domain_;
  Participant p_;
  Topic<hexnav_msg_MissionRequest> mission_topic_;
  Topic<hexnav_msg_ReplanRequest> replan_topic_;
  Topic<hexnav_msg_GlobalPath> path_topic_;
  Topic<hexnav_msg_PlannerStatus> status_topic_;
  Writer<hexnav_msg_MissionRequest> missions_;
  Writer<hexnav_msg_ReplanRequest> replans_;
  Reader<hexnav_msg_GlobalPath> paths_;
  Reader<hexnav_msg_PlannerStatus> statuses_;
  WaitSet ws_;
};

// Error lines the service logs, for asserting what it said.
struct LogCapture {
  std::mutex m;
  std::vector<std::string> errors;
  std::vector<std::string> infos;
  LogFn fn() {
    return [this](LogLevel level, const std::string& line) {
      std::lock_guard lk(m);
      (level == LogLevel::error ? errors : infos).push_back(line);
    };
  }
  bool error_contains(const std::string& text) {
    std::lock_guard lk(m);
    return std::any_of(errors.begin(), errors.end(), [&](const std::string& e) { return e.find(text) != std::string::npos; });
  }
};

PlannerServiceOptions options_for(const Bus& bus, LogCapture* log = nullptr) {
  PlannerServiceOptions o;
  o.domain_id = bus.id();
  o.planner_id = 4;
  o.status_period_s = 0.2;
  o.quiet = true;
  // The tests compare replans with icaco_planner() run without a deadline: a 50 ms one could cut
  // a run short under a sanitizer on a loaded machine (the deadline has its own tests).
  o.replan_deadline_ms = 0.0;
  if (log != nullptr) o.log = log->fn();
  return o;
}

void mission_yaml(Sample<hexnav_msg_MissionRequest>& r, std::uint32_t vehicle, std::uint64_t mission, std::uint64_t seed,
                  const std::string& yaml, const std::string& source, hexnav_msg_PlanAlgorithm algorithm = hexnav_msg_ALGO_ICACO) {
  r->vehicle_id = vehicle;
  r->mission_id = mission;
  r->seed = seed;
  r->algorithm = algorithm;
  set_scenario_yaml(*r, yaml, source);
}

void mission_fields(Sample<hexnav_msg_MissionRequest>& r, std::uint32_t vehicle, std::uint64_t mission, std::uint64_t seed,
                    const Scenario& s, hexnav_msg_PlanAlgorithm algorithm = hexnav_msg_ALGO_ICACO) {
  r->vehicle_id = vehicle;
  r->mission_id = mission;
  r->seed = seed;
  r->algorithm = algorithm;
  set_scenario_fields(*r, s);
}

struct Disk {
  Vec2 center_m;
  double radius_m;
};

void replan_request(Sample<hexnav_msg_ReplanRequest>& r, std::uint32_t vehicle, std::uint64_t mission, std::uint32_t request_id,
                    Vec2 from_m, const std::vector<Disk>& avoid, double inflation_m) {
  r->vehicle_id = vehicle;
  r->mission_id = mission;
  r->request_id = request_id;
  r->reason = hexnav_msg_REPLAN_KEY_NODE_COVERED;
  r->from_m = {from_m.x, from_m.y};
  reserve(r->avoid, static_cast<std::uint32_t>(avoid.size()));
  r->avoid._length = static_cast<std::uint32_t>(avoid.size());
  for (std::size_t i = 0; i < avoid.size(); ++i)
    r->avoid._buffer[i] = {1, static_cast<std::int32_t>(i), {avoid[i].center_m.x, avoid[i].center_m.y}, avoid[i].radius_m};
  r->inflation_m = inflation_m;
}

std::vector<planner::Keepout> keepouts(const std::vector<Disk>& d) {
  std::vector<planner::Keepout> k;
  for (const Disk& x : d) k.push_back({x.center_m, x.radius_m});
  return k;
}

// A mission's plan flies key_nodes(cells); a replan's, planner::replan_key_nodes (the first
// move's cell too: docs/mission-planner.md#replanning).
void check_key_nodes(const PathRecord& p, const Grid& g, bool replan = false) {
  CHECK(p.key_node_cells == (replan ? planner::replan_key_nodes(g, p.cells) : key_nodes(g, p.cells)));
  REQUIRE(p.key_nodes_m.size() == p.key_node_cells.size());
  for (std::size_t i = 0; i < p.key_nodes_m.size(); ++i) {
    CHECK(p.key_nodes_m[i].x == g.center(p.key_node_cells[i]).x);
    CHECK(p.key_nodes_m[i].y == g.center(p.key_node_cells[i]).y);
  }
}

// A disk over the plan's next key node seen from cells[1] (one cell's worth: 400 m + 50 m of
// inflation stays inside the 500 m to a neighbour's edge), and where the vehicle is.
struct Blocked {
  Vec2 from_m;
  Cell covered;
  std::vector<Disk> avoid;
};
Blocked block_next_key_node(const PathRecord& plan, const Grid& g, Cell goal) {
  REQUIRE(plan.cells.size() > 3);
  Blocked b;
  b.from_m = g.center(plan.cells[1]);
  auto it = std::find_if(plan.key_node_cells.begin() + 1, plan.key_node_cells.end(), [&](Cell c) { return c != plan.cells[1] && c != plan.cells[2]; });
  REQUIRE(it != plan.key_node_cells.end());
  REQUIRE(*it != goal);
  b.covered = *it;
  b.avoid = {{g.center(*it), 400.0}};
  return b;
}

}  // namespace

TEST_CASE("a mission in YAML or field form gets plan 1, the core planner's path with the mission's seed", "[planner_dds][service]") {
  Bus bus(kDomainBase + 0);
  PlannerService service(options_for(bus));
  const Scenario terrain = library("terrain-20.yaml");
  const Scenario utrap = library("u-trap-20.yaml");

  Sample<hexnav_msg_MissionRequest> yaml, fields, caco;
  mission_yaml(yaml, 1, 11, 42, library_yaml("terrain-20.yaml"), "terrain-20.yaml");
  mission_fields(fields, 2, 21, 5, terrain, hexnav_msg_ALGO_EXACT);
  mission_fields(caco, 3, 31, 9, utrap, hexnav_msg_ALGO_CACO);
  bus.send(*yaml);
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
  bus.send(*yaml);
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
      {4, [&](auto& r) { mission_yaml(r, 1, 4, 1, "name: x\ngrid: {rows: 1, cols: 5}\nstart: [0,0]\ngoal: [0,1]\n", "bad.yaml"); }, "bad.yaml:2"},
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
  mission_yaml(m, 1, 7, 100, library_yaml("terrain-20.yaml"), "terrain-20.yaml");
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
    mission_yaml(m, 1, 12, 2, library_yaml("terrain-20.yaml"), "terrain-20.yaml");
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
  Bus bus(120);
  LogCapture log;
  PlannerServiceOptions o = options_for(bus, &log);
  o.max_vehicles = 2;
  PlannerService service(o);
  const std::string yaml = library_yaml("u-trap-20.yaml");
  Sample<hexnav_msg_MissionRequest> m1, m2, m3, m4;
  mission_yaml(m1, 1, 11, 1, yaml, "u-trap-20.yaml", hexnav_msg_ALGO_EXACT);
  mission_yaml(m2, 2, 21, 1, yaml, "u-trap-20.yaml", hexnav_msg_ALGO_EXACT);
  mission_yaml(m3, 3, 31, 1, yaml, "u-trap-20.yaml", hexnav_msg_ALGO_EXACT);
  mission_yaml(m4, 4, 41, 1, yaml, "u-trap-20.yaml", hexnav_msg_ALGO_EXACT);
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
  Bus bus(121);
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
  const std::string yaml = library_yaml("terrain-20.yaml");

  // Vehicle 1 leaves the field 0 (the service's default), vehicle 2 asks for 1e-6 ms, vehicle 3
  // for an hour (the run ends at the certified optimum long before), vehicle 4 flies CACO.
  const std::vector<double> budgets{0.0, 1e-6, 3.6e6, 0.0};
  for (std::uint32_t v = 1; v <= 4; ++v) {
    Sample<hexnav_msg_MissionRequest> m;
    mission_yaml(m, v, 70 + v, 100, yaml, "terrain-20.yaml", v == 4 ? hexnav_msg_ALGO_CACO : hexnav_msg_ALGO_ICACO);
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
  Bus bus(208);
  PlannerService service(options_for(bus));
  std::uint64_t mission_id = 7;
  for (const char* file : {"terrain-20.yaml", "u-trap-20.yaml"}) {
    INFO(file);
    const Scenario s = library(file);
    const Grid& g = s.map.grid();
    Sample<hexnav_msg_MissionRequest> m;
    mission_yaml(m, 1, mission_id, 100, library_yaml(file), file);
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
