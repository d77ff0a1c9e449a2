#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hexnav/common/vec2.hpp"

namespace hexnav {

// A cell in offset coordinates: row 0 is the bottom row, col 0 the left column.
struct Cell {
  int row = 0;
  int col = 0;
  constexpr auto operator<=>(const Cell&) const = default;
};

enum class Layout : std::uint8_t {
  hex,      // pointy-top hexagons, odd-r offset rows (the paper's grid)
  square8,  // squares with the Moore neighbourhood (the paper's Experiment 1 baseline)
};

std::string_view to_string(Layout layout);
// "[row, col]", as scenario files write cells.
std::string to_string(Cell c);

// Axial coordinates of an odd-r offset cell (Red Blob Games: q = col - (row - (row & 1)) / 2).
struct Axial {
  double q = 0.0;
  double r = 0.0;
};
inline Axial axial_of(Cell c) { return {static_cast<double>(c.col - (c.row - (c.row & 1)) / 2), static_cast<double>(c.row)}; }

// The odd-r offset cell holding fractional axial coordinates: Red Blob Games' cube rounding
// (round each of q, r, s = -q - r and fix the one that moved most). Ties round half up. The cell
// may be off any grid.
inline Cell hex_round(Axial a) {
  const double s = -a.q - a.r;
  double q = std::floor(a.q + 0.5);
  double r = std::floor(a.r + 0.5);
  const double rs = std::floor(s + 0.5);
  const double dq = std::abs(q - a.q);
  const double dr = std::abs(r - a.r);
  const double ds = std::abs(rs - s);
  if (dq > dr && dq > ds) {
    q = -r - rs;
  } else if (dr > ds) {
    r = -q - rs;
  }
  const int row = static_cast<int>(r);
  // (row - (row & 1)) is even, so halving it is exact for negative rows too.
  return {row, static_cast<int>(q) + (row - (row & 1)) / 2};
}

// Geometry and topology of a rows x cols grid whose adjacent cells are spacing_m apart
// (docs/model.md). Directions are numbered clockwise from east:
//   hex:     0 E, 1 SE, 2 SW, 3 W, 4 NW, 5 NE           (60 deg apart)
//   square8: 0 E, 1 SE, 2 S, 3 SW, 4 W, 5 NW, 6 N, 7 NE  (45 deg apart)
// Direction d points at angle -d * (360 / direction_count()) deg from +x.
class Grid {
 public:
  static constexpr int kMaxDirections = 8;

  // rows, cols in [1, 4096] (scenarios need >= 2) and spacing_m > 0; asserted.
  Grid(Layout layout, int rows, int cols, double spacing_m);

  Layout layout() const { return layout_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double spacing_m() const { return spacing_m_; }
  int cell_count() const { return rows_ * cols_; }
  int direction_count() const { return layout_ == Layout::hex ? 6 : 8; }

  bool contains(Cell c) const { return c.row >= 0 && c.row < rows_ && c.col >= 0 && c.col < cols_; }
  int index(Cell c) const { return c.row * cols_ + c.col; }
  Cell cell(int index) const { return {index / cols_, index % cols_}; }

  // Centre of a cell in the map frame (origin at the centre of (0, 0)).
  Vec2 center(Cell c) const;
  // The cell whose area contains p (hex: cube rounding, Red Blob Games), or nullopt off the grid.
  std::optional<Cell> cell_at(Vec2 p) const;

  // The neighbour in direction dir (0 <= dir < direction_count()), or nullopt off the grid.
  std::optional<Cell> neighbor(Cell c, int dir) const;
  // The direction from a to its neighbour b, or nullopt when they are not adjacent.
  std::optional<int> direction_between(Cell a, Cell b) const;
  // Length of one move in direction dir: spacing (hex, square orthogonal) or sqrt(2)*spacing.
  double step_length_m(int dir) const;
  // Angle between two move directions, in [0, pi].
  double turn_angle_rad(int dir_from, int dir_to) const;
  // Heading of direction dir, radians from +x counter-clockwise, in (-pi, pi].
  double direction_heading_rad(int dir) const;

  // Corners of the cell's polygon, counter-clockwise (6 for hex, 4 for square8; rest unused).
  int corner_count() const { return layout_ == Layout::hex ? 6 : 4; }
  std::array<Vec2, 6> corners(Cell c) const;
  // Circumradius of a cell: centre-to-corner distance.
  double cell_circumradius_m() const;

  // Axis-aligned bounds of the whole grid area (union of all cell polygons).
  Vec2 min_corner_m() const;
  Vec2 max_corner_m() const;

 private:
  Layout layout_;
  int rows_;
  int cols_;
  double spacing_m_;
};

}  // namespace hexnav
