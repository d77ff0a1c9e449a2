#pragma once

#include <span>
#include <string>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/result.hpp"

namespace hexnav {

// What the project reports about a cell path (through cell centres).
struct PathMetrics {
  CostBreakdown cost;
  int turns = 0;                // cells where the move direction changes
  double turn_angle_rad = 0.0;  // sum of the direction changes
};

// Checks a cell path: non-empty, starts at start, ends at goal, every cell free, every move
// allowed by Map::step, no cell twice. The Error names the first offending index.
Result<bool> validate_path(const Map& map, std::span<const Cell> cells, Cell start, Cell goal);

// Cost through the cell centres (CostModel::polyline) and turns.
PathMetrics path_metrics(const Map& map, const CostModel& model, std::span<const Cell> cells);

// Key nodes (section 5): start, every cell where the direction changes, goal.
std::vector<Cell> key_nodes(const Grid& grid, std::span<const Cell> cells);

// Cell centres of a path.
std::vector<Vec2> path_points(const Grid& grid, std::span<const Cell> cells);

}  // namespace hexnav
