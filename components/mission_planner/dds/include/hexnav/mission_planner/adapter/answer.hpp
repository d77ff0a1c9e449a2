#pragma once

// The planner's answer to a mission or a replan request, before it becomes a GlobalPath. The
// functions here are the whole of what the service computes: same inputs, same answer, so a
// restarted planner repeats itself exactly. One exception: an ICACO replan that its deadline
// (Mission::replan_deadline_ms) cuts short answers the best path found by then, which depends on
// the machine's speed; Answer::deadline_hit says when that happened.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/grid.hpp"
#include "hexnav/mission_planner/adapter/mission.hpp"

namespace hexnav::planner::adapter {

enum class AnswerStatus : std::uint8_t {
  ok,        // cells hold the path
  no_path,   // the request was sound but there is no way; reason says why
  rejected,  // the request was bad; reason names the field
};
std::string_view to_string(AnswerStatus s);  // "PLAN_OK", "PLAN_NO_PATH", "PLAN_REJECTED"

struct Answer {
  std::uint32_t vehicle_id = 0;
  std::uint64_t mission_id = 0;
  std::uint32_t plan_id = 0;  // 1: the mission's initial plan; 1 + k: the answer to replan request k
  AnswerStatus status = AnswerStatus::rejected;
  std::string reason;         // empty when ok
  std::optional<Algorithm> algorithm;  // empty when a rejected request named none usable
  std::uint64_t seed = 0;
  std::vector<Cell> cells;    // start (the vehicle's cell for a replan) .. goal; empty unless ok
  // The key nodes to fly; empty: key_nodes(cells). A replan's are planner::replan_key_nodes.
  std::vector<Cell> key_nodes;
  // A replan's way out of a pocket: a point flown to between key nodes 0 and 1
  // (planner::ReplanAnswer::via_m).
  std::optional<Vec2> via_m;
  double runtime_ms = 0.0;    // wall time of the planning call
  // The path's certified gap to the exact optimum, % (ICACO, exact; nullopt for CACO), and
  // whether the replan deadline (Mission::replan_deadline_ms) ended the run.
  std::optional<double> gap_pct;
  std::optional<double> optimum_cost;  // the exact optimum F the gap is measured against; set with gap_pct
  bool deadline_hit = false;
  // Whose path flies ("icaco", "exact", "caco") and why (planner::Plan::flown, flown_why);
  // the fewest turns of an optimal path when known (GlobalPath.optimum_turns).
  std::string flown;
  std::string flown_why;
  std::optional<int> optimum_turns;
  // The run was stopped by the cancel flag: a superseded request or a shutdown. Not an answer:
  // the service publishes nothing for it.
  bool cancelled = false;
};

// Plan 1 of a mission: its algorithm from start to goal with the mission's seed.
// `graph`, when given, is mission_graph(mission), kept (the planner service's); null: one is
// built for this answer. The answer is the same either way.
Answer answer_mission(const Mission& mission, const std::atomic<bool>* cancel = nullptr, const CellGraph* graph = nullptr);
// The answer to a replan of the mission (same vehicle and mission id, asserted):
// planner::replan_around from replan.from_m with the disks (radius + inflation_m) closed, the
// mission's algorithm, seed + request_id.
Answer answer_replan(const Mission& mission, const Replan& replan, const std::atomic<bool>* cancel = nullptr,
                     const CellGraph* graph = nullptr);
// A rejection of a bad request, reason naming the field.
Answer rejection(std::uint32_t vehicle_id, std::uint64_t mission_id, std::uint32_t plan_id, std::string reason);

}  // namespace hexnav::planner::adapter
