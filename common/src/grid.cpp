#include "hexnav/common/grid.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

namespace hexnav {
namespace {

constexpr double kSqrt3 = std::numbers::sqrt3;

// (dcol, drow) per direction, clockwise from east (docs/model.md).
constexpr int kHexEven[6][2] = {{+1, 0}, {0, -1}, {-1, -1}, {-1, 0}, {-1, +1}, {0, +1}};
constexpr int kHexOdd[6][2] = {{+1, 0}, {+1, -1}, {0, -1}, {-1, 0}, {0, +1}, {+1, +1}};
constexpr int kSquare[8][2] = {{+1, 0}, {+1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, +1}, {0, +1}, {+1, +1}};

double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

}  // namespace

std::string to_string(Cell c) { return "[" + std::to_string(c.row) + ", " + std::to_string(c.col) + "]"; }

std::string_view to_string(Layout layout) { return layout == Layout::hex ? "hex" : "square8"; }

Grid::Grid(Layout layout, int rows, int cols, double spacing_m)
    : layout_(layout), rows_(rows), cols_(cols), spacing_m_(spacing_m) {
  assert(rows >= 1 && rows <= 4096 && cols >= 1 && cols <= 4096);
  assert(spacing_m > 0.0 && std::isfinite(spacing_m));
}

Vec2 Grid::center(Cell c) const {
  if (layout_ == Layout::square8) return {spacing_m_ * c.col, spacing_m_ * c.row};
  const double shift = (c.row & 1) ? 0.5 : 0.0;
  return {spacing_m_ * (c.col + shift), spacing_m_ * (kSqrt3 / 2.0) * c.row};
}

std::optional<Cell> Grid::cell_at(Vec2 p) const {
  Cell c;
  if (layout_ == Layout::square8) {
    c = {static_cast<int>(std::lround(p.y / spacing_m_)), static_cast<int>(std::lround(p.x / spacing_m_))};
  } else {
    // Axial coordinates of a pointy-top layout with circumradius size = spacing / sqrt(3),
    // then cube rounding (Red Blob Games, "Hexagonal Grids": pixel to hex).
    const double size = spacing_m_ / kSqrt3;
    const Axial a{(kSqrt3 / 3.0 * p.x - 1.0 / 3.0 * p.y) / size, (2.0 / 3.0 * p.y) / size};
    if (!(std::abs(a.q) < 1e7 && std::abs(a.r) < 1e7)) return std::nullopt;  // also NaN
    c = hex_round(a);
  }
  if (!contains(c)) return std::nullopt;
  return c;
}

std::optional<Cell> Grid::neighbor(Cell c, int dir) const {
  assert(dir >= 0 && dir < direction_count());
  const int* d = layout_ == Layout::square8 ? kSquare[dir] : ((c.row & 1) ? kHexOdd[dir] : kHexEven[dir]);
  const Cell n{c.row + d[1], c.col + d[0]};
  if (!contains(n)) return std::nullopt;
  return n;
}

std::optional<int> Grid::direction_between(Cell a, Cell b) const {
  for (int d = 0; d < direction_count(); ++d) {
    const auto n = neighbor(a, d);
    if (n && *n == b) return d;
  }
  return std::nullopt;
}

double Grid::step_length_m(int dir) const {
  if (layout_ == Layout::square8 && (dir & 1)) return spacing_m_ * std::numbers::sqrt2;
  return spacing_m_;
}

double Grid::turn_angle_rad(int dir_from, int dir_to) const {
  const int n = direction_count();
  const int diff = std::abs(dir_from - dir_to) % n;
  const int steps = diff < n - diff ? diff : n - diff;
  return steps * (2.0 * std::numbers::pi / n);
}

double Grid::direction_heading_rad(int dir) const {
  return wrap_pi(-dir * (2.0 * std::numbers::pi / direction_count()));
}

std::array<Vec2, 6> Grid::corners(Cell c) const {
  std::array<Vec2, 6> out{};
  const Vec2 o = center(c);
  if (layout_ == Layout::square8) {
    const double h = spacing_m_ / 2.0;
    out[0] = {o.x + h, o.y - h};
    out[1] = {o.x + h, o.y + h};
    out[2] = {o.x - h, o.y + h};
    out[3] = {o.x - h, o.y - h};
    return out;
  }
  const double r = cell_circumradius_m();
  for (int i = 0; i < 6; ++i) {
    const double a = std::numbers::pi / 6.0 + i * std::numbers::pi / 3.0;  // pointy top: 30 deg + 60 i
    out[i] = {o.x + r * std::cos(a), o.y + r * std::sin(a)};
  }
  return out;
}

double Grid::cell_circumradius_m() const {
  return layout_ == Layout::hex ? spacing_m_ / kSqrt3 : spacing_m_ / std::numbers::sqrt2;
}

Vec2 Grid::min_corner_m() const {
  if (layout_ == Layout::square8) return {-spacing_m_ / 2.0, -spacing_m_ / 2.0};
  return {-spacing_m_ / 2.0, -cell_circumradius_m()};
}

Vec2 Grid::max_corner_m() const {
  if (layout_ == Layout::square8) {
    return {spacing_m_ * (cols_ - 1) + spacing_m_ / 2.0, spacing_m_ * (rows_ - 1) + spacing_m_ / 2.0};
  }
  const double max_x = spacing_m_ * (cols_ - 1) + spacing_m_ / 2.0 + (rows_ > 1 ? spacing_m_ / 2.0 : 0.0);
  return {max_x, spacing_m_ * (kSqrt3 / 2.0) * (rows_ - 1) + cell_circumradius_m()};
}

}  // namespace hexnav
