#include "hexnav/common/path.hpp"

#include <set>

namespace hexnav {
Result<bool> validate_path(const Map& map, std::span<const Cell> cells, Cell start, Cell goal) {
  if (cells.empty()) return Error{"path", "is empty"};
  if (cells.front() != start) return Error{"path[0]", to_string(cells.front()) + " is not the start " + to_string(start)};
  if (cells.back() != goal) {
    return Error{"path[" + std::to_string(cells.size() - 1) + "]", to_string(cells.back()) + " is not the goal " + to_string(goal)};
  }
  std::set<Cell> seen;
  const Grid& g = map.grid();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string where = "path[" + std::to_string(i) + "]";
    if (!map.is_free(cells[i])) return Error{where, to_string(cells[i]) + " is off the grid or an obstacle"};
    if (!seen.insert(cells[i]).second) return Error{where, to_string(cells[i]) + " is visited twice"};
    if (i == 0) continue;
    const auto dir = g.direction_between(cells[i - 1], cells[i]);
    if (!dir) return Error{where, to_string(cells[i]) + " is not adjacent to " + to_string(cells[i - 1])};
    if (!map.step(cells[i - 1], *dir)) {
      return Error{where, "the move " + to_string(cells[i - 1]) + " -> " + to_string(cells[i]) + " cuts an obstacle's corner"};
    }
  }
  return true;
}

std::vector<Vec2> path_points(const Grid& grid, std::span<const Cell> cells) {
  std::vector<Vec2> pts;
  pts.reserve(cells.size());
  for (Cell c : cells) pts.push_back(grid.center(c));
  return pts;
}

PathMetrics path_metrics(const Map& map, const CostModel& model, std::span<const Cell> cells) {
  PathMetrics m;
  const Grid& g = map.grid();
  const auto pts = path_points(g, cells);
  m.cost = model.polyline(pts);
  for (std::size_t i = 2; i < cells.size(); ++i) {
    const auto d0 = g.direction_between(cells[i - 2], cells[i - 1]);
    const auto d1 = g.direction_between(cells[i - 1], cells[i]);
    if (d0 && d1 && *d0 != *d1) {
      ++m.turns;
      m.turn_angle_rad += g.turn_angle_rad(*d0, *d1);
    }
  }
  return m;
}

std::vector<Cell> key_nodes(const Grid& grid, std::span<const Cell> cells) {
  std::vector<Cell> out;
  if (cells.empty()) return out;
  out.push_back(cells.front());
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) {
    const auto d0 = grid.direction_between(cells[i - 1], cells[i]);
    const auto d1 = grid.direction_between(cells[i], cells[i + 1]);
    if (d0 != d1) out.push_back(cells[i]);
  }
  if (cells.size() > 1) out.push_back(cells.back());
  return out;
}

}  // namespace hexnav
