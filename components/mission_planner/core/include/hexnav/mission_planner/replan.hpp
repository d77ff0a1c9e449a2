#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/mission_planner/icaco.hpp"

namespace hexnav::planner {

// A global planner as a function: plan on `map` from start to goal with `seed`. Empty cells =
// no path, with a message why. The closed loop (`hexnav fly`) and the mission planner service
// both call planners through this, so they give the same answers.
struct PlanAnswer {
  std::vector<Cell> cells;
  std::string message;  // why there is no path; for a path cut short by the deadline, what happened
  double runtime_ms = 0.0;
  // The path's certified gap to the exact optimum in percent (>= 0, 0 when it is the optimum),
  // when the planner knows the optimum (ICACO, exact); nullopt otherwise (CACO) or without a path.
  std::optional<double> gap_pct;
  // The exact optimum F the gap is measured against (Plan::optimum_cost); set with gap_pct.
  std::optional<double> optimum_cost;
  bool deadline_hit = false;  // the deadline ended the run: cells are the best found by then
  // Whose path cells are ("icaco", "exact", "caco"; empty without a path) and why that one flies
  // (docs/mission-planner.md "What flies"): ICACO's plan within max_gap_pct, else the exact
  // fewest-turn path.
  std::string flown;
  std::string flown_why;
  // The fewest turns of any optimal path (Plan::optimum_turns), when known.
  std::optional<int> optimum_turns;
  // ICACO's own certified gap when its plan did not fly (the exact path's gap_pct is 0).
  std::optional<double> colony_gap_pct;
};
using PlanFunction = std::function<PlanAnswer(const Map& map, const CostModel& model, Cell start, Cell goal, std::uint64_t seed)>;
// `cancel` (optional, must outlive the function) stops a run early: the mission planner service
// sets it when a newer request supersedes the one being planned, or on shutdown. A cancelled run
// answers no cells ("cancelled"); an uncancelled one is the same with or without the flag.
// ICACO with its default preset (docs/mission-planner.md), the mission planner's algorithm.
// deadline_ms > 0 makes it anytime (docs/mission-planner.md#anytime-replans): the run stops
// at deadline_ms after the call and answers the best path found so far with its certified gap
// (deadline_hit); when no ant has reached the goal by then, the exact (Dijkstra) path, gap 0,
// saying so in the message. A run ends when its colony converges (IcacoConfig::
// stop_after_stagnant_iterations), the deadline passes or the iterations run out; never on
// the certified optimum.
//
// What flies (docs/mission-planner.md "What flies"): ICACO's plan when its certified gap is at
// most max_gap_pct, else the exact fewest-turn path (Plan::optimum_cells, computed beside the
// colony), with PlanAnswer::flown and flown_why saying which and why.
PlanFunction icaco_planner(const std::atomic<bool>* cancel = nullptr, double deadline_ms = 0.0,
                           double max_gap_pct = 1.0);
// The mission planner's max_gap_pct unless told otherwise: 1 %. ICACO's misses on unseen maps
// are mostly 0.1-1.5 % above the optimum, and the flown trajectory's F differs from its cell
// path's by about as much (IDWA cuts the corners), so below 1 % the colony's plan is as good
// to fly; above it the exact path is measurably cheaper and costs nothing more to fly.
inline constexpr double kDefaultMaxGapPct = 1.0;
// The anytime run behind icaco_planner(cancel, deadline_ms), for callers that hold a Problem
// (hexnav plan --deadline-ms): `colony` planned within `bounds`; when the deadline passed before
// any ant reached the goal, the exact (Dijkstra) plan instead, with status deadline_exceeded,
// its message saying so, and a gap of 0. Otherwise the colony's plan unchanged.
inline constexpr std::string_view kExactFallbackMessage = "deadline passed before an ant reached the goal: the exact path";
Plan plan_anytime(const Icaco& colony, const Problem& problem, const Bounds& bounds, std::uint64_t seed,
                  const ProgressFn& progress = {});
// The deadline replans get unless a mission says otherwise (the planner service's
// --replan-deadline-ms, adapter::Mission::replan_deadline_ms).
inline constexpr double kDefaultReplanDeadlineMs = 50.0;
// ICACO with the given config (a preset or a reading, e.g. IcacoConfig::paper() for Table 2).
PlanFunction icaco_planner(const IcacoConfig& config, const std::atomic<bool>* cancel = nullptr);
// The classic CACO baseline (Table 1 parameters).
PlanFunction caco_planner(const std::atomic<bool>* cancel = nullptr);
// Exact Dijkstra (fast, for tests that are about flying, not planning).
PlanFunction exact_planner(const std::atomic<bool>* cancel = nullptr);

// A disk to keep out of (a known pop-up in a replan).
struct Keepout {
  Vec2 center_m;
  double radius_m = 0.0;
};

// The cells a disk touches: those whose polygon comes closer than radius_m to its centre.
std::vector<Cell> cells_covered(const Grid& grid, Vec2 center_m, double radius_m);

// The answer to a replan request: a path from the cell under from_m to goal around every
// keep-out disk. A disk closes each move whose flown segment (cell centre to cell centre) passes
// within radius + inflation_m of its centre, so a narrow passage stays open when the line
// through it keeps that distance (docs/mission-planner.md#replanning); cells whose centre lies
// that close are closed too. The vehicle's own cell stays open, and a move out of it is tested
// from from_m, where the vehicle is: the answer's key nodes (replan_key_nodes) make that move's
// end the first one flown to. A disk whose radius + inflation_m the vehicle is already within
// keeps only the vehicle's distance to its centre (a pop-up that appeared on or near the
// vehicle: the way out stays open).
// When the disks close every way on from the vehicle's cell, legs off the graph out of it are
// searched (ReplanAnswer::pocket_exit); acceptance_radius_m is the executive's (where it turns
// from one leg onto the next).
// plan.cells is empty, with a message, when the vehicle is not over a free cell, a disk covers
// the goal, the disks cut every way, or the planner finds none.
struct ReplanAnswer {
  std::optional<Cell> from;
  PlanAnswer plan;
  std::vector<Cell> key_nodes;  // replan_key_nodes(plan.cells): what the executive flies
  // No move out of the vehicle's cell led on, and the path leaves the vehicle's pocket by one or
  // two straight legs off the cell graph (docs/mission-planner.md#replanning): the executive flies
  // vehicle -> via_m (when set) -> key node 1 (an exit cell's centre) -> the rest. Each leg was
  // tested as flown: it keeps every disk's distance and inflation_m from terrain. plan.cells
  // lists the cells under the legs, then the plan on from the exit cell.
  bool pocket_exit = false;
  std::optional<Vec2> via_m;
};
// The key nodes of a replanned path: key_nodes(cells) (start, turns, goal) with cells[1] always
// one. The executive flies from where it is to key node 1, so the first leg ends at the first
// move's cell, the segment replan_around tested from the vehicle, not at the first turn.
std::vector<Cell> replan_key_nodes(const Grid& grid, std::span<const Cell> cells);
// The points the executive flies for an answer: its key nodes' centres, with via_m after key
// node 0 when the answer leaves a pocket by two legs.
std::vector<Vec2> replan_points(const Grid& grid, const ReplanAnswer& answer);

ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal, std::span<const Keepout> keepouts,
                           double inflation_m, const PlanFunction& planner, std::uint64_t seed,
                           double acceptance_radius_m = 200.0);

}  // namespace hexnav::planner
