#include "hexnav/common/grid.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>
#include <random>
#include <vector>

using namespace hexnav;

namespace {

// Red Blob Games' cube coordinates (q, r, s), and their odd-r offset conversion
// (redblobgames.com/grids/hexagons, "Offset coordinates" / "Conversions").
struct Cube {
  int q, r, s;
  bool operator==(const Cube&) const = default;
};
Cube cube_of(Cell c) {
  const int q = c.col - (c.row - (c.row & 1)) / 2;
  return {q, c.row, -q - c.row};
}
Cell cell_of(Cube h) { return {h.r, h.q + (h.r - (h.r & 1)) / 2}; }
int cube_distance(Cube a, Cube b) { return (std::abs(a.q - b.q) + std::abs(a.r - b.r) + std::abs(a.s - b.s)) / 2; }

// Their published direction vectors, in their order.
const std::array<Cube, 6> kCubeDirections = {{{1, 0, -1}, {1, -1, 0}, {0, -1, 1}, {-1, 0, 1}, {-1, 1, 0}, {0, 1, -1}}};

int bfs_steps(const Grid& g, Cell a, Cell b) {
  std::vector<int> dist(static_cast<std::size_t>(g.cell_count()), -1);
  std::deque<Cell> open{a};
  dist[g.index(a)] = 0;
  while (!open.empty()) {
    const Cell c = open.front();
    open.pop_front();
    if (c == b) return dist[g.index(c)];
    for (int d = 0; d < g.direction_count(); ++d) {
      if (auto n = g.neighbor(c, d); n && dist[g.index(*n)] < 0) {
        dist[g.index(*n)] = dist[g.index(c)] + 1;
        open.push_back(*n);
      }
    }
  }
  return -1;
}

}  // namespace

TEST_CASE("hex centres follow model.md (odd-r, pointy top)", "[grid]") {
  const Grid g(Layout::hex, 10, 12, 1000.0);
  CHECK(g.center({0, 0}) == Vec2{0.0, 0.0});
  CHECK(g.center({0, 3}).x == Approx(3000.0));
  CHECK(g.center({1, 0}).x == Approx(500.0));  // odd rows shifted right by half a cell
  CHECK(g.center({1, 0}).y == Approx(1000.0 * std::sqrt(3.0) / 2.0));
  CHECK(g.center({4, 2}).x == Approx(2000.0));
  CHECK(g.center({4, 2}).y == Approx(4000.0 * std::sqrt(3.0) / 2.0));
}

TEST_CASE("all six hex neighbours are one spacing away, in the stated directions", "[grid]") {
  const Grid g(Layout::hex, 8, 8, 577.0);
  for (Cell c : {Cell{2, 3}, Cell{3, 3}, Cell{4, 1}, Cell{5, 6}}) {
    for (int d = 0; d < 6; ++d) {
      const auto n = g.neighbor(c, d);
      REQUIRE(n);
      const Vec2 v = g.center(*n) - g.center(c);
      CHECK(v.norm() == Approx(577.0));
      CHECK(std::atan2(v.y, v.x) == Approx(g.direction_heading_rad(d)).margin(1e-12));
      CHECK(g.direction_between(c, *n) == d);
      CHECK(g.step_length_m(d) == 577.0);
    }
  }
  // docs/model.md's (dcol, drow) tables, literally.
  CHECK(g.neighbor({2, 3}, 1) == Cell{1, 3});
  CHECK(g.neighbor({2, 3}, 2) == Cell{1, 2});
  CHECK(g.neighbor({2, 3}, 4) == Cell{3, 2});
  CHECK(g.neighbor({3, 3}, 1) == Cell{2, 4});
  CHECK(g.neighbor({3, 3}, 4) == Cell{4, 3});
  CHECK(g.neighbor({3, 3}, 5) == Cell{4, 4});
  CHECK_FALSE(g.neighbor({0, 0}, 2));
  CHECK_FALSE(g.neighbor({0, 0}, 3));
  CHECK_FALSE(g.neighbor({7, 7}, 0));
}

TEST_CASE("odd-r offset matches Red Blob Games' cube coordinates", "[grid]") {
  const Grid g(Layout::hex, 16, 16, 1000.0);
  // Round trip offset -> cube -> offset over the grid.
  for (int i = 0; i < g.cell_count(); ++i) CHECK(cell_of(cube_of(g.cell(i))) == g.cell(i));
  // Their published neighbour vector hex_neighbor(Hex(1,-2,1), 2) == Hex(1,-3,2), and the
  // direction set: every neighbour differs by one of their six direction vectors. Their r axis
  // points down the screen, ours north, so a translation keeps rows on the grid.
  const Cube t{0, 8, -8};
  const Cube from{1 + t.q, -2 + t.r, 1 + t.s};
  const Cube to{1 + t.q, -3 + t.r, 2 + t.s};
  const auto dir = g.direction_between(cell_of(from), cell_of(to));
  REQUIRE(dir);
  for (int i = 0; i < g.cell_count(); ++i) {
    const Cell c = g.cell(i);
    for (int d = 0; d < 6; ++d) {
      const auto n = g.neighbor(c, d);
      if (!n) continue;
      const Cube a = cube_of(c), b = cube_of(*n);
      const Cube diff{b.q - a.q, b.r - a.r, b.s - a.s};
      CHECK(std::find(kCubeDirections.begin(), kCubeDirections.end(), diff) != kCubeDirections.end());
    }
  }
  // Their published distance: hex_distance(Hex(3,-7,4), Hex(0,0,0)) == 7; moves on our grid agree.
  const Cube origin{2, 8, -10};
  const Cube far{origin.q + 3, origin.r - 7, origin.s + 4};
  CHECK(cube_distance(origin, far) == 7);
  CHECK(bfs_steps(g, cell_of(origin), cell_of(far)) == 7);
  // And step counts equal cube distance everywhere on an open grid.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, g.cell_count() - 1);
  for (int k = 0; k < 50; ++k) {
    const Cell a = g.cell(pick(rng)), b = g.cell(pick(rng));
    CHECK(bfs_steps(g, a, b) == cube_distance(cube_of(a), cube_of(b)));
  }
}

TEST_CASE("pixel to hex: Red Blob Games' rounding vectors and the nearest-centre property", "[grid]") {
  const Grid g(Layout::hex, 20, 20, 1000.0);
  // hex_round(hex_lerp(a, b, 0.499)) == a and (..., 0.501) == b, for a = (0,0,0) b = (1,-1,0),
  // c = (0,-1,1), translated onto the grid and taken through pixel space.
  const Cube t{3, 10, -13};
  const Cell a = cell_of({t.q, t.r, t.s});
  const Cell b = cell_of({t.q + 1, t.r - 1, t.s});
  const Cell c = cell_of({t.q, t.r - 1, t.s + 1});
  auto lerp = [&](Cell x, Cell y, double u) { return g.center(x) + (g.center(y) - g.center(x)) * u; };
  CHECK(g.cell_at(lerp(a, b, 0.499)) == a);
  CHECK(g.cell_at(lerp(a, b, 0.501)) == b);
  CHECK(g.cell_at(lerp(a, c, 0.499)) == a);
  CHECK(g.cell_at(lerp(a, c, 0.501)) == c);
  // Centres map to themselves; any point maps to the cell with the nearest centre.
  for (int i = 0; i < g.cell_count(); ++i) CHECK(g.cell_at(g.center(g.cell(i))) == g.cell(i));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 19000.0), uy(0.0, 19.0 * 866.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{ux(rng), uy(rng)};
    const auto got = g.cell_at(p);
    REQUIRE(got);
    double best = 1e300;
    for (int i = 0; i < g.cell_count(); ++i) best = std::min(best, distance(p, g.center(g.cell(i))));
    CHECK(distance(p, g.center(*got)) == Approx(best).margin(1e-6));
  }
  CHECK_FALSE(g.cell_at({-2000.0, 0.0}));
  CHECK_FALSE(g.cell_at({0.0, 1e6}));
}

TEST_CASE("hex corners, bounds and turn angles", "[grid]") {
  const Grid g(Layout::hex, 5, 6, 1000.0);
  const double r = 1000.0 / std::sqrt(3.0);
  CHECK(g.cell_circumradius_m() == Approx(r));
  for (const Vec2& p : g.corners({2, 2})) CHECK(distance(p, g.center({2, 2})) == Approx(r));
  // Two adjacent cells share exactly two corners.
  int shared = 0;
  for (const Vec2& p : g.corners({2, 2}))
    for (const Vec2& q : g.corners({2, 3})) shared += distance(p, q) < 1e-6;
  CHECK(shared == 2);
  CHECK(g.min_corner_m().x == Approx(-500.0));
  CHECK(g.max_corner_m().x == Approx(6000.0));
  CHECK(g.max_corner_m().y == Approx(4 * 866.0254 + r).epsilon(1e-6));
  CHECK(g.turn_angle_rad(0, 0) == 0.0);
  CHECK(g.turn_angle_rad(0, 1) == Approx(std::numbers::pi / 3));
  CHECK(g.turn_angle_rad(0, 5) == Approx(std::numbers::pi / 3));
  CHECK(g.turn_angle_rad(1, 4) == Approx(std::numbers::pi));
  CHECK(g.turn_angle_rad(5, 1) == Approx(2 * std::numbers::pi / 3));
}

TEST_CASE("square8 grid: Moore neighbourhood, diagonal length, pixel to cell", "[grid]") {
  const Grid g(Layout::square8, 6, 6, 1000.0);
  CHECK(g.direction_count() == 8);
  const Cell c{3, 3};
  for (int d = 0; d < 8; ++d) {
    const auto n = g.neighbor(c, d);
    REQUIRE(n);
    const Vec2 v = g.center(*n) - g.center(c);
    CHECK(v.norm() == Approx(g.step_length_m(d)));
    CHECK(std::atan2(v.y, v.x) == Approx(g.direction_heading_rad(d)).margin(1e-12));
  }
  CHECK(g.step_length_m(1) == Approx(1000.0 * std::sqrt(2.0)));
  CHECK(g.turn_angle_rad(0, 2) == Approx(std::numbers::pi / 2));
  CHECK(g.turn_angle_rad(7, 1) == Approx(std::numbers::pi / 2));
  CHECK(g.cell_at({2400.0, 3499.0}) == Cell{3, 2});
  CHECK_FALSE(g.cell_at({-600.0, 0.0}));
  CHECK(g.corner_count() == 4);
}
