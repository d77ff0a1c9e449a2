#include "hexnav/hil/ground_station.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/wire/modes.hpp"

namespace hexnav::hil {

using namespace hexnav::dds;

namespace {

hexnav_msg_PlanAlgorithm to_msg(Algorithm a) {
  switch (a) {
    case Algorithm::icaco: return hexnav_msg_ALGO_ICACO;
    case Algorithm::caco: return hexnav_msg_ALGO_CACO;
    case Algorithm::exact: return hexnav_msg_ALGO_EXACT;
  }
  return hexnav_msg_ALGO_ICACO;
}

}  // namespace

GroundStation::GroundStation(const SimTopics& t, const SimOptions& o)
    : o_(o),
      secured_(t.participant.secured()),
      missions_(t.participant, t.mission, profile::mission_request()),
      paths_(t.participant, t.path, profile::global_path()),
      requests_(t.participant, t.request, profile::replan_request(), vehicle_partition(o.vehicle_id)),  // secured: its vehicle's executive only
      // secured: its vehicle's partition, and each status's writer checked (executive_status is per vehicle)
      status_(t.participant, t.status, profile::executive_status(), vehicle_partition(o.vehicle_id), status_writers_) {}

void GroundStation::attach(WaitSet& ws) const {
  ws.attach(paths_.data_condition(), 1);
  ws.attach(requests_.data_condition(), 2);
  ws.attach(status_.data_condition(), 4);
}

void GroundStation::send_mission(const Scenario& scenario) {
  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = o_.vehicle_id;
  r->stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  r->mission_id = o_.mission_id;
  r->seed = o_.seed;
  r->algorithm = to_msg(o_.algo);
  r->replan_deadline_ms = o_.replan_deadline_ms;
  // The scenario as typed fields (a fleet's: this vehicle's start and goal, and every member).
  if (const auto bad = set_scenario_fields(*r, scenario)) throw std::invalid_argument(bad->to_string());
  check(missions_.write(*r), "write MissionRequest");
}

void GroundStation::take() {
  paths_.take_each([&](const hexnav_msg_GlobalPath& g, const dds_sample_info_t& info) {
    if (!info.valid_data || g.vehicle_id != o_.vehicle_id || g.mission_id != o_.mission_id) return;
    PathAnswer a;
    a.status = g.status;
    a.reason = g.reason;
    a.runtime_ms = g.runtime_ms;
    if (g.gap_pct >= 0.0) a.gap_pct = g.gap_pct;  // -1 (no certificate) and NaN: none
    a.deadline_hit = g.deadline_hit;
    a.flown = g.flown;
    a.flown_why = g.flown_why;
    if (g.optimum_turns >= 0) a.optimum_turns = g.optimum_turns;
    a.cells.reserve(g.cells._length);
    for (uint32_t i = 0; i < g.cells._length; ++i) a.cells.push_back({g.cells._buffer[i].row, g.cells._buffer[i].col});
    newest_plan_ = std::max(newest_plan_, g.plan_id);
    answers_[g.plan_id] = std::move(a);
  });
  requests_.take_each([&](const hexnav_msg_ReplanRequest& r, const dds_sample_info_t& info) {
    if (!info.valid_data || r.vehicle_id != o_.vehicle_id || r.mission_id != o_.mission_id) return;
    RequestInfo ri;
    ri.reason = executive::adapter::from_msg(r.reason).value_or(executive::Reason::none);
    ri.from_m = {r.from_m.x_m, r.from_m.y_m};
    requests_seen_[r.request_id] = ri;
  });
  status_.take_each([&](const hexnav_msg_ExecutiveStatus& s, const dds_sample_info_t& info) {
    if (!info.valid_data || s.vehicle_id != o_.vehicle_id) return;
    if (secured_ && !status_writers_.writer_in(info, WriterPartitions::Prefix::vehicle, s.vehicle_id)) {
      ++exec_.forged;
      return;
    }
    exec_.seen = true;
    exec_.mission_id = s.mission_id;
    exec_.plan_id = s.plan_id;
    if (s.mission_id != o_.mission_id) return;
    exec_.have_status = true;
    exec_.sync_timeouts = s.sync_timeouts;
    exec_.stale_ticks = s.stale_ticks;
    exec_.rejected_states = s.rejected_states;
    exec_.rejected_threats = s.rejected_threats;
    exec_.rejected_paths = s.rejected_paths;
    exec_.realtime_sched = s.realtime_sched;
  });
}

const PathAnswer* GroundStation::answer(std::uint32_t plan_id) const {
  const auto a = answers_.find(plan_id);
  return a == answers_.end() ? nullptr : &a->second;
}

const RequestInfo* GroundStation::request(std::uint32_t request_id) const {
  const auto r = requests_seen_.find(request_id);
  return r == requests_seen_.end() ? nullptr : &r->second;
}

bool GroundStation::executive_has_plan() const { return exec_.seen && exec_.mission_id == o_.mission_id && exec_.plan_id >= 1; }

flight::ReplanEvent GroundStation::replan_event(std::uint32_t id, double t, const Map& map) const {
  flight::ReplanEvent ev;
  ev.t_s = t;
  if (const RequestInfo* r = request(id)) {
    ev.reason = r->reason;
    // As the planner does (planner::replan_around): the cell under the vehicle, when free.
    const auto cell = map.grid().cell_at(r->from_m);
    if (cell && map.is_free(*cell)) ev.from = *cell;
  }
  if (const PathAnswer* a = answer(1 + id)) {
    ev.planner_ms = a->runtime_ms;
    if (a->status == hexnav_msg_PLAN_OK && !a->cells.empty()) {
      ev.ok = true;
      ev.cells = a->cells;
      ev.gap_pct = a->gap_pct;
      ev.deadline_hit = a->deadline_hit;
      ev.flown = a->flown;
    } else {
      ev.message = a->reason;
    }
  } else {
    ev.message = "no answer before the flight ended";
  }
  return ev;
}

PlanProblem initial_plan_problem(const PathAnswer& a, const Scenario& vehicle, std::uint64_t mission_id) {
  if (a.status == hexnav_msg_PLAN_REJECTED) return {2, "mission " + std::to_string(mission_id) + " rejected by the mission planner: " + a.reason};
  if (a.status != hexnav_msg_PLAN_OK || a.cells.empty()) return {1, vehicle.source + ": the global planner found no path: " + a.reason};
  if (auto ok = validate_path(vehicle.map, a.cells, vehicle.start, vehicle.goal); !ok)
    return {1, "the mission planner's initial plan is not a path of the scenario: " + ok.error().to_string()};
  return {};
}

}  // namespace hexnav::hil
