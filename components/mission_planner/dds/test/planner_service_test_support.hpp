// Shared by the planner service's test files (planner_service_test, planner_service_limits_test):
// a test bus on one DDS domain (missions, replans, the answers and statuses it reads), the
// service's options on it, library scenarios, and checks of the answers' paths and key nodes.
#pragma once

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
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/mission_planner/adapter/planner_service.hpp"
#include "process.hpp"

using namespace hexnav;
using namespace hexnav::dds;
using namespace hexnav::planner::adapter;
using namespace std::chrono_literals;

namespace hexnav::planner::service_test {


// The brief gives the planner's tests domains 10..19, one per case, so parallel runs never meet.
inline constexpr dds_domainid_t kDomainBase = 10;
// Generous: ICACO is quick on these maps, but a loaded CI machine is slow.
inline constexpr auto kTimeout = 60s;

inline std::filesystem::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? s : ".";
}

inline std::string library_yaml(const std::string& name) { return test::read_text(source_dir() / "sim/scenarios" / name); }

inline Scenario library(const std::string& name) {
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

inline PathRecord record_of(const hexnav_msg_GlobalPath& p) {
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

inline PlannerServiceOptions options_for(const Bus& bus, LogCapture* log = nullptr) {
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

inline void mission_fields(Sample<hexnav_msg_MissionRequest>& r, std::uint32_t vehicle, std::uint64_t mission, std::uint64_t seed,
                    const Scenario& s, hexnav_msg_PlanAlgorithm algorithm = hexnav_msg_ALGO_ICACO) {
  r->vehicle_id = vehicle;
  r->mission_id = mission;
  r->seed = seed;
  r->algorithm = algorithm;
  REQUIRE_FALSE(set_scenario_fields(*r, s));  // (a fleet scenario: vehicle must be one of its vehicles)
}

struct Disk {
  Vec2 center_m;
  double radius_m;
};

inline void replan_request(Sample<hexnav_msg_ReplanRequest>& r, std::uint32_t vehicle, std::uint64_t mission, std::uint32_t request_id,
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

inline std::vector<planner::Keepout> keepouts(const std::vector<Disk>& d) {
  std::vector<planner::Keepout> k;
  for (const Disk& x : d) k.push_back({x.center_m, x.radius_m});
  return k;
}

// A mission's plan flies key_nodes(cells); a replan's, planner::replan_key_nodes (the first
// move's cell too: docs/mission-planner.md#replanning).
inline void check_key_nodes(const PathRecord& p, const Grid& g, bool replan = false) {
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
inline Blocked block_next_key_node(const PathRecord& plan, const Grid& g, Cell goal) {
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


}  // namespace hexnav::planner::service_test
