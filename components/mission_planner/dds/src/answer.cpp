#include "hexnav/mission_planner/adapter/answer.hpp"

#include <cassert>
#include <chrono>
#include <memory>
#include <mutex>

namespace hexnav::planner::adapter {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Answer finish(Answer a, const Plan& plan, const std::atomic<bool>* cancel) {
  // A run that finished just as it was superseded is still superseded: the flag decides.
  a.cancelled = cancel != nullptr && cancel->load(std::memory_order_relaxed);
  if (plan.cells.empty()) {
    a.status = AnswerStatus::no_path;
    a.reason = plan.message.empty() ? "the planner found no path" : plan.message;
  } else {
    a.status = AnswerStatus::ok;
    a.cells = plan.cells;
    a.gap_pct = plan.gap_pct();
    a.optimum_cost = plan.optimum_cost;
    a.deadline_hit = plan.deadline_hit();
    a.flown = plan.flown;
    a.flown_why = plan.flown_why;
    a.optimum_turns = plan.optimum_turns;
  }
  return a;
}

// The kept graph, or one built into `own` when there is none.
const CellGraph& graph_of(const Mission& mission, const CellGraph* kept, std::shared_ptr<const CellGraph>& own) {
  if (kept != nullptr) return *kept;
  own = mission_graph(mission);
  return *own;
}

}  // namespace

std::string_view to_string(AnswerStatus s) {
  switch (s) {
    case AnswerStatus::ok: return "PLAN_OK";
    case AnswerStatus::no_path: return "PLAN_NO_PATH";
    case AnswerStatus::rejected: return "PLAN_REJECTED";
  }
  return "?";
}

namespace {

// The fleet's plan, made once for all its members: every vehicle's MissionRequest carries the
// whole fleet, so the first request plans it and the others take their part (plan_fleet is
// deterministic, so this is what planning it again would give). One entry: the last fleet.
struct FleetCache {
  std::mutex mutex;
  bool valid = false;
  std::uint64_t mission_id = 0, seed = 0;
  Algorithm algorithm = Algorithm::icaco;
  std::string source;
  std::size_t members = 0;
  FleetPlan plan;
  double runtime_ms = 0.0;
};
FleetCache& fleet_cache() {
  static FleetCache c;
  return c;
}

}  // namespace

Answer answer_mission(const Mission& mission, const std::atomic<bool>* cancel, const CellGraph* kept) {
  Answer a;
  a.vehicle_id = mission.vehicle_id;
  a.mission_id = mission.mission_id;
  a.plan_id = 1;
  a.algorithm = mission.algorithm;
  a.seed = mission.plan_seed();
  const Scenario& s = mission.scenario;
  const auto t0 = std::chrono::steady_clock::now();
  Bounds bounds;
  bounds.cancel = cancel;
  if (mission.is_fleet()) {
    FleetCache& c = fleet_cache();
    std::lock_guard lock(c.mutex);
    const bool same = c.valid && c.mission_id == mission.mission_id && c.seed == mission.seed && c.algorithm == mission.algorithm &&
                      c.source == s.source && c.members == mission.fleet.size();
    if (!same) {
      c.valid = false;
      c.plan = plan_fleet(s.map, s.cost_model(), mission.fleet, mission.fleet_options, planner_for(mission.algorithm), mission.seed,
                          bounds);
      c.runtime_ms = ms_since(t0);
      const bool cancelled = cancel != nullptr && cancel->load(std::memory_order_relaxed);
      c.valid = !cancelled && c.plan.plans.size() == mission.fleet.size();
      c.mission_id = mission.mission_id;
      c.seed = mission.seed;
      c.algorithm = mission.algorithm;
      c.source = s.source;
      c.members = mission.fleet.size();
    }
    if (mission.fleet_index >= c.plan.plans.size()) {
      a.runtime_ms = ms_since(t0);
      return finish(std::move(a), Plan{}, cancel);
    }
    const Plan& plan = c.plan.plans[mission.fleet_index];
    a.runtime_ms = c.plan.plans[mission.fleet_index].runtime_ms;
    return finish(std::move(a), plan, cancel);
  }
  std::shared_ptr<const CellGraph> own;
  const CellGraph& graph = graph_of(mission, kept, own);
  const Plan plan = planner_for(mission.algorithm, 0.0, mission.max_gap_pct)(graph.problem(s.start, s.goal), bounds, a.seed);
  a.runtime_ms = ms_since(t0);
  return finish(std::move(a), plan, cancel);
}

Answer answer_replan(const Mission& mission, const Replan& replan, const std::atomic<bool>* cancel, const CellGraph* kept) {
  assert(replan.vehicle_id == mission.vehicle_id && replan.mission_id == mission.mission_id);
  Answer a;
  a.vehicle_id = mission.vehicle_id;
  a.mission_id = mission.mission_id;
  a.plan_id = replan.plan_id();
  a.algorithm = mission.algorithm;
  a.seed = replan.seed(mission);
  const Scenario& s = mission.scenario;
  const auto t0 = std::chrono::steady_clock::now();
  // A new goal (a ground station's NEW_GOAL) replaces the mission's; off the grid it is the
  // mission's (the executive checked it against the same map).
  Cell goal = s.goal;
  if (replan.goal_m) {
    if (const std::optional<Cell> c = s.map.grid().cell_at(*replan.goal_m)) goal = *c;
  }
  std::shared_ptr<const CellGraph> own;
  Bounds bounds;
  bounds.cancel = cancel;
  const ReplanAnswer r = replan_around(graph_of(mission, kept, own), replan.from_m, goal, replan.avoid, replan.inflation_m,
                                       planner_for(mission.algorithm, mission.replan_deadline_ms, mission.max_gap_pct), a.seed,
                                       200.0, bounds);
  a.runtime_ms = ms_since(t0);
  a = finish(std::move(a), r.plan, cancel);
  if (a.status == AnswerStatus::ok) {
    a.key_nodes = r.key_nodes;
    a.via_m = r.via_m;
  }
  return a;
}

Answer rejection(std::uint32_t vehicle_id, std::uint64_t mission_id, std::uint32_t plan_id, std::string reason) {
  Answer a;
  a.vehicle_id = vehicle_id;
  a.mission_id = mission_id;
  a.plan_id = plan_id;
  a.status = AnswerStatus::rejected;
  a.reason = std::move(reason);
  return a;
}

}  // namespace hexnav::planner::adapter
