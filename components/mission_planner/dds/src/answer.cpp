#include "hexnav/mission_planner/adapter/answer.hpp"

#include <cassert>
#include <chrono>

namespace hexnav::planner::adapter {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Answer finish(Answer a, const PlanAnswer& plan, const std::atomic<bool>* cancel) {
  // A run that finished just as it was superseded is still superseded: the flag decides.
  a.cancelled = cancel != nullptr && cancel->load(std::memory_order_relaxed);
  if (plan.cells.empty()) {
    a.status = AnswerStatus::no_path;
    a.reason = plan.message.empty() ? "the planner found no path" : plan.message;
  } else {
    a.status = AnswerStatus::ok;
    a.cells = plan.cells;
  }
  return a;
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

Answer answer_mission(const Mission& mission, const std::atomic<bool>* cancel) {
  Answer a;
  a.vehicle_id = mission.vehicle_id;
  a.mission_id = mission.mission_id;
  a.plan_id = 1;
  a.algorithm = mission.algorithm;
  a.seed = mission.seed;
  const Scenario& s = mission.scenario;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanAnswer plan = planner_for(mission.algorithm, cancel)(s.map, s.cost_model(), s.start, s.goal, a.seed);
  a.runtime_ms = ms_since(t0);
  return finish(std::move(a), plan, cancel);
}

Answer answer_replan(const Mission& mission, const Replan& replan, const std::atomic<bool>* cancel) {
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
  const ReplanAnswer r = replan_around(s.map, s.cost_model(), replan.from_m, goal, replan.avoid, replan.inflation_m,
                                       planner_for(mission.algorithm, cancel), a.seed);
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
