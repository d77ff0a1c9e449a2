#pragma once

// The ground station (docs/hil-sim.md#roles): writes the MissionRequest, and takes what comes back
// for this vehicle and mission: the GlobalPaths (the initial plan and the replan answers, by
// plan_id), the executive's ReplanRequests and its ExecutiveStatus. Called from the mission's one
// thread only (take() between waits on the mission's WaitSet).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/hil/topics.hpp"

namespace hexnav::hil {

// A GlobalPath of this mission, as far as the record needs it.
struct PathAnswer {
  hexnav_msg_PlanStatus status = hexnav_msg_PLAN_NO_PATH;
  std::string reason;
  std::vector<Cell> cells;
  double runtime_ms = 0.0;
  std::optional<double> gap_pct;  // GlobalPath.gap_pct when >= 0 (certified); none for -1 (caco)
  bool deadline_hit = false;      // GlobalPath.deadline_hit
  std::string flown;              // GlobalPath.flown, flown_why, optimum_turns (none for -1)
  std::string flown_why;
  std::optional<int> optimum_turns;
};

// Why a mission's initial plan cannot be flown (empty: it can): rejected by the planner (exit 2),
// no path, or not a path of `vehicle` (its map, start and goal). `mission_id` names the mission in
// the rejection. Shared by the single-vehicle and the fleet mission.
struct PlanProblem {
  int exit_code = 1;
  std::string message;
  bool ok() const { return message.empty(); }
};
PlanProblem initial_plan_problem(const PathAnswer& a, const Scenario& vehicle, std::uint64_t mission_id);

// A ReplanRequest of this mission.
struct RequestInfo {
  executive::Reason reason = executive::Reason::none;
  Vec2 from_m;
};

// The executive's last ExecutiveStatus of this vehicle.
struct ExecutiveReport {
  bool seen = false;               // any status of this vehicle
  std::uint64_t mission_id = 0;    // of the last one (any mission)
  std::uint32_t plan_id = 0;
  // The counters of the last status of this mission (have_status: one came).
  bool have_status = false;
  std::uint64_t sync_timeouts = 0;
  std::uint64_t stale_ticks = 0;
  std::uint64_t rejected_states = 0;
  std::uint64_t rejected_threats = 0;
  std::uint64_t rejected_paths = 0;
  bool realtime_sched = false;
  // Secured: statuses keyed this vehicle whose writer is not in its partition v<N> (forged:
  // another executive's key), or not resolved; rejected, never taken as this vehicle's.
  std::uint64_t forged = 0;
};

class GroundStation {
 public:
  // Uses the options' vehicle_id, mission_id, seed and algo.
  GroundStation(const SimTopics& topics, const SimOptions& options);

  // Attaches the three readers' data conditions to ws (the mission waits on it).
  void attach(dds::WaitSet& ws) const;

  // Writes the MissionRequest: the scenario as typed fields (dds::set_scenario_fields; for a
  // fleet scenario the part of the options' vehicle_id, with every member). Throws
  // dds::DdsError when the write fails, std::invalid_argument when vehicle_id is not one of a
  // fleet scenario's vehicles.
  void send_mission(const Scenario& scenario);

  // Takes everything waiting on the three readers (other vehicles and missions are ignored).
  void take();

  // The answer with this plan_id (1: the initial plan, 1 + k: the answer to replan request k).
  const PathAnswer* answer(std::uint32_t plan_id) const;
  bool answered(std::uint32_t request_id) const { return answer(1 + request_id) != nullptr; }
  const RequestInfo* request(std::uint32_t request_id) const;
  // The highest plan_id of this mission seen (SimClock.plan_id).
  std::uint32_t newest_plan() const { return newest_plan_; }
  // The executive says it flies this mission with a plan (plan_id >= 1).
  bool executive_has_plan() const;
  const ExecutiveReport& executive() const { return exec_; }
  // Samples taken on the three readers, of any vehicle or mission: what has come in.
  unsigned long long taken() const { return paths_.counts().valid + requests_.counts().valid + status_.counts().valid; }

  // The replan event of request `id`, made at t, as the record has it: the reason and cell from
  // the request (the cell under from_m when free, as the planner computes it), the rest from the
  // answer, or "no answer before the flight ended".
  flight::ReplanEvent replan_event(std::uint32_t id, double t, const Map& map) const;

 private:
  const SimOptions& o_;
  bool secured_;
  dds::Writer<hexnav_msg_MissionRequest> missions_;
  dds::Reader<hexnav_msg_GlobalPath> paths_;
  dds::Reader<hexnav_msg_ReplanRequest> requests_;
  dds::WriterPartitions status_writers_;  // secured: whom each status writer speaks for (outlives status_)
  dds::Reader<hexnav_msg_ExecutiveStatus> status_;

  std::map<std::uint32_t, PathAnswer> answers_;       // by plan_id
  std::map<std::uint32_t, RequestInfo> requests_seen_;  // by request_id
  std::uint32_t newest_plan_ = 0;
  ExecutiveReport exec_;
};

}  // namespace hexnav::hil
