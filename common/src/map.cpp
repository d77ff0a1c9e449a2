#include "hexnav/common/map.hpp"

#include <deque>

namespace hexnav {

Map::Map(Grid grid) : grid_(grid), blocked_(static_cast<std::size_t>(grid.cell_count()), 0), free_count_(grid.cell_count()) {}

void Map::set_obstacle(Cell c, bool obstacle) {
  auto& b = blocked_[grid_.index(c)];
  if (static_cast<bool>(b) == obstacle) return;
  b = obstacle ? 1 : 0;
  free_count_ += obstacle ? -1 : 1;
}

void Map::close_edge(Cell c, int dir) {
  const auto to = grid_.neighbor(c, dir);
  if (!to) return;
  const int dirs = grid_.direction_count();
  if (closed_.empty()) closed_.assign(blocked_.size() * static_cast<std::size_t>(dirs), 0);
  closed_[static_cast<std::size_t>(grid_.index(c)) * dirs + dir] = 1;
  closed_[static_cast<std::size_t>(grid_.index(*to)) * dirs + (dir + dirs / 2) % dirs] = 1;
}

std::optional<Cell> Map::step(Cell from, int dir) const {
  const auto to = grid_.neighbor(from, dir);
  if (!to || !is_free(*to) || edge_closed(grid_.index(from), dir)) return std::nullopt;
  if (grid_.layout() == Layout::square8 && (dir & 1)) {
    // No corner cutting: both orthogonal cells beside a diagonal move must be free.
    const auto a = grid_.neighbor(from, (dir + 7) % 8);
    const auto b = grid_.neighbor(from, (dir + 1) % 8);
    if (!a || !b || !is_free(*a) || !is_free(*b)) return std::nullopt;
  }
  return to;
}

bool Map::reachable(Cell from, Cell to) const {
  if (!is_free(from) || !is_free(to)) return false;
  std::vector<std::uint8_t> seen(blocked_.size(), 0);
  std::deque<Cell> open{from};
  seen[grid_.index(from)] = 1;
  while (!open.empty()) {
    const Cell c = open.front();
    open.pop_front();
    if (c == to) return true;
    for (int d = 0; d < grid_.direction_count(); ++d) {
      const auto n = step(c, d);
      if (n && !seen[grid_.index(*n)]) {
        seen[grid_.index(*n)] = 1;
        open.push_back(*n);
      }
    }
  }
  return false;
}

}  // namespace hexnav
