#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/mission_planner/planner.hpp"

namespace hexnav::planner {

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
  Plan plan;  // a mission planner's (planner.hpp): cells only when there is a path to fly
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

// `graph` is the mission's map under its threats, kept between replans (the planner service's
// adapter::mission_graph): the map with the disks closed reuses its move costs (CellGraph's narrower
// constructor), so a replan computes no threat exposure again. bounds.cancel stops the run.
ReplanAnswer replan_around(const CellGraph& graph, Vec2 from_m, Cell goal, std::span<const Keepout> keepouts,
                           double inflation_m, const Planner& planner, std::uint64_t seed,
                           double acceptance_radius_m = 200.0, const Bounds& bounds = {});
// The same, the graph built from `map` and `model` first (a caller without one kept).
ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal, std::span<const Keepout> keepouts,
                           double inflation_m, const Planner& planner, std::uint64_t seed,
                           double acceptance_radius_m = 200.0, const Bounds& bounds = {});

}  // namespace hexnav::planner
