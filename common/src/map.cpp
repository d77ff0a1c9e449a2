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

std::optional<Cell> Map::step(Cell from, int dir) const {
  const auto to = grid_.neighbor(from, dir);
  if (!to || !is_free(*to)) return std::nullopt;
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
