#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "hexnav/common/grid.hpp"

namespace hexnav {

// A grid whose cells are free or obstacles (terrain, boundary). Obstacles are impassable.
class Map {
 public:
  explicit Map(Grid grid);

  const Grid& grid() const { return grid_; }

  bool is_free(Cell c) const { return grid_.contains(c) && !blocked_[grid_.index(c)]; }
  bool is_free(int index) const { return !blocked_[index]; }
  void set_obstacle(Cell c, bool obstacle = true);
  int free_count() const { return free_count_; }

  // The cell reached by one move from `from` in direction dir, or nullopt when the move leaves
  // the grid, lands on an obstacle, or (square8) cuts the corner of an obstacle: a diagonal move
  // needs both orthogonal cells beside it free.
  std::optional<Cell> step(Cell from, int dir) const;

  // True when `to` is reachable from `from` over free cells with the grid's moves.
  bool reachable(Cell from, Cell to) const;

 private:
  Grid grid_;
  std::vector<std::uint8_t> blocked_;
  int free_count_;
};

}  // namespace hexnav
