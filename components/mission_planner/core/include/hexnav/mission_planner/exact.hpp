#pragma once

#include <cstdint>
#include <span>

#include "hexnav/mission_planner/plan.hpp"

namespace hexnav::planner {

// What plan_exact optimises.
enum class ExactObjective : std::uint8_t {
  // Among all paths of optimal F, one with the fewest turns (the default; docs/mission-planner.md
  // "Exact planner"): F first, then turns.
  cost_then_turns,
  // F only, ties by heap order (the plain Dijkstra; the benchmarks' BM_Exact reference).
  cost_only,
};

// The exact optimum of F over cell paths, and among optimal paths one with the fewest turns
// (docs/mission-planner.md "Exact planner"). cost_then_turns: a Dijkstra from the start and
// one from the goal (cells, binary heap with lazy deletion over flat arrays) give every cell's
// cost from the start and to the goal; a move u -> v lies on an optimal path when
// from_start(u) + F(u, v) + to_goal(v) <= F* (1 + kCostTieTolerance); a 0-1 breadth-first
// search over (cell, arrival direction) on those moves, a turn costing 1, gives the fewest
// turns. Plan::optimum_cost is F*, Plan::optimum_turns the fewest turns, Plan::cost the F of
// the path returned (F* up to the tolerance). cost_only: the first Dijkstra alone, stopping at
// the goal; optimum_turns stays unknown. The cancel flag and deadline are polled every few
// thousand heap pops. bounds.max_iterations is not used. Deterministic.
Plan plan_exact(const Problem& problem, const Bounds& bounds = {},
                ExactObjective objective = ExactObjective::cost_then_turns);

// Direction changes along a cell path (common/path.hpp's PathMetrics::turns, without a cost model).
int count_turns(const Grid& grid, std::span<const Cell> cells);

}  // namespace hexnav::planner
