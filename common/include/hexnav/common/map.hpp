#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "hexnav/common/grid.hpp"

namespace hexnav {

// A grid whose cells are free or obstacles (terrain, boundary). Obstacles are impassable, and
// so is a closed edge between two free cells (a replan's pop-up blocking the flown segment).
class Map {
 public:
  explicit Map(Grid grid);

  const Grid& grid() const { return grid_; }

  bool is_free(Cell c) const { return grid_.contains(c) && !blocked_[grid_.index(c)]; }
  bool is_free(int index) const { return !blocked_[index]; }
  void set_obstacle(Cell c, bool obstacle = true);
  int free_count() const { return free_count_; }

  // Closes the move from c in direction dir and its reverse (Map::step stays symmetric). A move
  // off the grid is ignored.
  void close_edge(Cell c, int dir);
  bool edge_closed(int index, int dir) const {
    return !closed_.empty() && closed_[static_cast<std::size_t>(index) * grid_.direction_count() + dir] != 0;
  }

  // The cell reached by one move from `from` in direction dir, or nullopt when the move leaves
  // the grid, lands on an obstacle, crosses a closed edge, or (square8) cuts the corner of an obstacle: a diagonal move
  // needs both orthogonal cells beside it free.
  std::optional<Cell> step(Cell from, int dir) const;

  // True when `to` is reachable from `from` over free cells with the grid's moves.
  bool reachable(Cell from, Cell to) const;

 private:
  Grid grid_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::uint8_t> closed_;  // cell x direction, empty until an edge is closed
  int free_count_;
};

}  // namespace hexnav
