#pragma once

#include "hexnav/mission_planner/plan.hpp"

namespace hexnav::planner {

// The exact optimum of F over cell paths: Dijkstra on the cells with EdgeCosts as edge
// weights (F is additive over edges, docs/model.md). Binary heap with lazy deletion over flat
// arrays; the cancel flag and deadline are polled every few thousand heap pops.
// bounds.max_iterations is not used. Ties between equal-cost paths are broken by the heap
// order (cost, then cell index), so the result is deterministic.
Plan plan_exact(const Problem& problem, const Bounds& bounds = {});

}  // namespace hexnav::planner
