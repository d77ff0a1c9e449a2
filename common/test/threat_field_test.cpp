// Over 500 lines on purpose: one test file per unit (threat_field.cpp); each FCL pitfall
// (docs/platform.md) and each query kind has its own named case and brute-force cross-check.
#include "hexnav/common/threat_field.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "hexnav/common/rng.hpp"

using namespace hexnav;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// FCL's separated distances are exact up to rounding (threat_field.cpp: GJK tolerance).
constexpr double kTol = 1e-6;

// --- Independent 2-D geometry: the answers FCL must reproduce. ---

double point_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return distance(p, a + ab * t);
}

// Proper or touching intersection of segments ab and cd.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const auto orient = [](Vec2 o, Vec2 p, Vec2 q) { return (p - o).cross(q - o); };
  const double d1 = orient(c, d, a);
  const double d2 = orient(c, d, b);
  const double d3 = orient(a, b, c);
  const double d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return point_segment(a, c, d) == 0.0 || point_segment(b, c, d) == 0.0 || point_segment(c, a, b) == 0.0 ||
         point_segment(d, a, b) == 0.0;
}

double segment_segment(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b), point_segment(d, a, b)});
}

struct Polygon {
  std::array<Vec2, 6> v{};
  int n = 0;
};

Polygon cell_polygon(const Grid& g, Cell c) { return {g.corners(c), g.corner_count()}; }

// Counter-clockwise convex polygon.
bool inside(Vec2 p, const Polygon& poly) {
  for (int i = 0; i < poly.n; ++i) {
    if ((poly.v[(i + 1) % poly.n] - poly.v[i]).cross(p - poly.v[i]) < 0.0) return false;
  }
  return true;
}

double point_polygon(Vec2 p, const Polygon& poly) {
  if (inside(p, poly)) return 0.0;
  double best = kInf;
  for (int i = 0; i < poly.n; ++i) best = std::min(best, point_segment(p, poly.v[i], poly.v[(i + 1) % poly.n]));
  return best;
}

double segment_polygon(Vec2 a, Vec2 b, const Polygon& poly) {
  if (inside(a, poly) || inside(b, poly)) return 0.0;
  double best = kInf;
  for (int i = 0; i < poly.n; ++i) best = std::min(best, segment_segment(a, b, poly.v[i], poly.v[(i + 1) % poly.n]));
  return best;
}

// Everything a field built from `map` holds, as polygons: obstacle cells and the ring.
struct Analytic {
  std::vector<Polygon> polys;
  std::vector<ThreatKind> kinds;

  explicit Analytic(const Map& map) {
    const Grid& g = map.grid();
    for (int row = -1; row <= g.rows(); ++row) {
      for (int col = -1; col <= g.cols(); ++col) {
        const Cell c{row, col};
        if (g.contains(c) && map.is_free(c)) continue;
        polys.push_back(cell_polygon(g, c));
        kinds.push_back(g.contains(c) ? ThreatKind::obstacle : ThreatKind::boundary);
      }
    }
  }
  double point(Vec2 p) const {
    double best = kInf;
    for (const auto& poly : polys) best = std::min(best, point_polygon(p, poly));
    return best;
  }
  double segment(Vec2 a, Vec2 b) const {
    double best = kInf;
    for (const auto& poly : polys) best = std::min(best, segment_polygon(a, b, poly));
    return best;
  }
};

Map free_map(Layout layout, int rows, int cols, double spacing) { return Map(Grid(layout, rows, cols, spacing)); }

Map random_map(Layout layout, int rows, int cols, double spacing, double fraction, std::uint64_t seed) {
  Map map = free_map(layout, rows, cols, spacing);
  Rng rng(seed);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (rng.uniform01() < fraction) map.set_obstacle({r, c});
    }
  }
  return map;
}

Vec2 polar(double length, double angle_rad) { return {length * std::cos(angle_rad), length * std::sin(angle_rad)}; }

}  // namespace

TEST_CASE("registers every obstacle cell and the ring just outside the grid", "[threat_field]") {
  Map map = free_map(Layout::hex, 12, 10, 1000.0);
  map.set_obstacle({3, 4});
  map.set_obstacle({7, 1});
  const ThreatField field(map, 5);
  CHECK(field.obstacle_count() == 2);
  CHECK(field.boundary_count() == 2 * (10 + 2) + 2 * 12);
  CHECK(field.popup_capacity() == 5);
  CHECK(field.active_popup_count() == 0);
  CHECK(field.grid().rows() == 12);
  CHECK(std::string(to_string(ThreatKind::boundary)) == "boundary");
  // No pop-up slots at all is allowed.
  ThreatField bare(map, 0);
  CHECK(bare.popup_capacity() == 0);
  CHECK(bare.nearest(map.grid().center({3, 4})).contact);
  CHECK(bare.nearest(map.grid().center({5, 5}), kInf, kMaskPopups).kind == ThreatKind::none);
}

TEST_CASE("point to a hexagon along a face normal is |p - c| - spacing/2", "[threat_field]") {
  Map map = free_map(Layout::hex, 5, 5, 1000.0);
  map.set_obstacle({2, 2});
  ThreatField field(map);
  const Vec2 c = map.grid().center({2, 2});
  // Pointy-top hexagon: face normals at 0, 60, ..., 300 degrees; inradius spacing/2.
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3.0;
    const Vec2 p = c + polar(700.0, a);
    const Proximity near = field.nearest(p, kInf, kMaskObstacles);
    CHECK(near.distance_m == Approx(700.0 - 500.0).margin(kTol));
    CHECK_FALSE(near.contact);
    CHECK(near.kind == ThreatKind::obstacle);
    CHECK(near.cell == Cell{2, 2});
    CHECK(distance(near.point_m, c + polar(500.0, a)) < 1e-6);
  }
  // Everything else (the ring) is farther, so the unmasked answer is the same.
  const Proximity all = field.nearest(c + Vec2{700.0, 0.0});
  CHECK(all.kind == ThreatKind::obstacle);
  CHECK(all.distance_m == Approx(200.0).margin(kTol));
}

TEST_CASE("point toward a hexagon corner is |p - corner|", "[threat_field]") {
  Map map = free_map(Layout::hex, 5, 5, 1000.0);
  map.set_obstacle({2, 2});
  ThreatField field(map);
  const Grid& g = map.grid();
  const Vec2 c = g.center({2, 2});
  const double r = 1000.0 / std::sqrt(3.0);
  const Vec2 corner = c + polar(r, std::numbers::pi / 6.0);
  const Proximity on_axis = field.nearest(c + polar(r + 150.0, std::numbers::pi / 6.0), kInf, kMaskObstacles);
  CHECK(on_axis.distance_m == Approx(150.0).margin(kTol));
  CHECK(distance(on_axis.point_m, corner) < 1e-6);
  // Any direction inside the corner's normal cone (0..60 degrees) still sees the corner.
  for (double deg : {5.0, 20.0, 45.0, 55.0}) {
    const Vec2 p = corner + polar(200.0, deg * std::numbers::pi / 180.0);
    const Proximity near = field.nearest(p, kInf, kMaskObstacles);
    CHECK(near.distance_m == Approx(200.0).margin(kTol));
    CHECK(distance(near.point_m, corner) < 1e-6);
  }
}

TEST_CASE("square8 cells are boxes: face and corner distances", "[threat_field]") {
  Map map = free_map(Layout::square8, 5, 5, 100.0);
  map.set_obstacle({2, 2});
  ThreatField field(map);
  const Vec2 c = map.grid().center({2, 2});  // (200, 200), half side 50
  const Proximity face = field.nearest(c + Vec2{80.0, 10.0}, kInf, kMaskObstacles);
  CHECK(face.distance_m == Approx(30.0).margin(kTol));
  CHECK(face.kind == ThreatKind::obstacle);
  CHECK(distance(face.point_m, c + Vec2{50.0, 10.0}) < 1e-6);
  const Proximity corner = field.nearest(c + Vec2{-80.0, -90.0}, kInf, kMaskObstacles);
  CHECK(corner.distance_m == Approx(50.0).margin(kTol));  // 3-4-5 from corner (-50, -50)
  CHECK(distance(corner.point_m, c + Vec2{-50.0, -50.0}) < 1e-6);
  // The ring is boxes too: a free edge cell's centre is half a side from it.
  const Proximity edge = field.nearest(map.grid().center({2, 0}));
  CHECK(edge.kind == ThreatKind::boundary);
  CHECK(edge.cell == Cell{2, -1});
  CHECK(edge.distance_m == Approx(50.0).margin(kTol));
}

TEST_CASE("a free edge cell's centre is spacing/2 from the boundary ring", "[threat_field]") {
  const Map map = free_map(Layout::hex, 3, 3, 1000.0);
  ThreatField field(map);
  CHECK(field.obstacle_count() == 0);
  // (1, 0) is on an odd row, shifted right: only its west neighbour (1, -1) is off the grid.
  const Vec2 p = map.grid().center({1, 0});
  const Proximity near = field.nearest(p);
  CHECK(near.kind == ThreatKind::boundary);
  CHECK(near.cell == Cell{1, -1});
  CHECK_FALSE(near.contact);
  CHECK(near.distance_m == Approx(500.0).margin(kTol));
  CHECK(distance(near.point_m, p - Vec2{500.0, 0.0}) < 1e-6);
}

TEST_CASE("a point outside the grid is in contact with the boundary", "[threat_field]") {
  const Map map = free_map(Layout::hex, 3, 3, 1000.0);
  ThreatField field(map);
  const Vec2 p = map.grid().center({1, 0}) - Vec2{510.0, 0.0};  // 10 m past the west edge
  REQUIRE_FALSE(map.grid().cell_at(p).has_value());
  const Proximity out = field.nearest(p);
  CHECK(out.contact);
  CHECK(out.distance_m == 0.0);
  CHECK(out.kind == ThreatKind::boundary);
  CHECK(out.cell == Cell{1, -1});
  CHECK(out.point_m == map.grid().center({1, -1}));
  // Beyond the ring nothing is in contact any more: only the ring is a thing.
  // The even ring rows stick out west: 2000 m west of (2, -1)'s centre is 1500 m from its face.
  const Proximity far = field.nearest(map.grid().center({2, -1}) - Vec2{2000.0, 0.0});
  CHECK(far.kind == ThreatKind::boundary);
  CHECK(far.cell == Cell{2, -1});
  CHECK_FALSE(far.contact);
  CHECK(far.distance_m == Approx(1500.0).margin(kTol));
}

TEST_CASE("the ring closes the grid: stepping off any edge cell lands in a ring cell", "[threat_field]") {
  for (Layout layout : {Layout::hex, Layout::square8}) {
    const Map map = free_map(layout, 6, 7, 1000.0);
    ThreatField field(map);
    const Grid& g = map.grid();
    int probes = 0;
    for (int i = 0; i < g.cell_count(); ++i) {
      const Cell c = g.cell(i);
      for (int dir = 0; dir < g.direction_count(); ++dir) {
        if (g.neighbor(c, dir)) continue;
        // Three quarters of a move: past the shared edge, short of the neighbour's centre.
        const double step = 0.75 * g.step_length_m(dir);
        const double heading = g.direction_heading_rad(dir);
        const Vec2 p = g.center(c) + polar(step, heading);
        const Proximity out = field.nearest(p);
        INFO(to_string(layout) << " cell " << to_string(c) << " dir " << dir);
        CHECK(out.contact);
        CHECK(out.kind == ThreatKind::boundary);
        CHECK_FALSE(g.contains(out.cell));
        CHECK(distance(g.center(out.cell), p) == Approx(0.25 * g.step_length_m(dir)).margin(1e-6));
        ++probes;
      }
    }
    CHECK(probes > 20);
  }
}

TEST_CASE("a point inside an obstacle: contact, distance 0, the cell's centre", "[threat_field]") {
  Map map = free_map(Layout::hex, 5, 5, 1000.0);
  map.set_obstacle({2, 3});
  ThreatField field(map);
  const Vec2 c = map.grid().center({2, 3});
  for (const Vec2 offset : {Vec2{0.0, 0.0}, Vec2{120.0, -300.0}, Vec2{-499.0, 0.0}}) {
    const Proximity in = field.nearest(c + offset);
    CHECK(in.contact);
    CHECK(in.distance_m == 0.0);
    CHECK(in.kind == ThreatKind::obstacle);
    CHECK(in.cell == Cell{2, 3});
    CHECK(in.point_m == c);
  }
}

TEST_CASE("segments: passing beside a hexagon, and crossing one", "[threat_field]") {
  Map map = free_map(Layout::hex, 5, 5, 1000.0);
  map.set_obstacle({2, 2});
  ThreatField field(map);
  const Vec2 c = map.grid().center({2, 2});
  const double r = 1000.0 / std::sqrt(3.0);

  // Horizontal, 700 m above the centre: nearest is the top corner (pointy top).
  const Proximity over = field.nearest_along(c + Vec2{-300.0, 700.0}, c + Vec2{300.0, 700.0}, kInf, kMaskObstacles);
  CHECK_FALSE(over.contact);
  CHECK(over.distance_m == Approx(700.0 - r).margin(kTol));
  CHECK(distance(over.point_m, c + Vec2{0.0, r}) < 1e-6);

  // Vertical, parallel to the east face at 100 m.
  const Proximity beside = field.nearest_along(c + Vec2{600.0, -200.0}, c + Vec2{600.0, 200.0}, kInf, kMaskObstacles);
  CHECK(beside.distance_m == Approx(100.0).margin(kTol));
  CHECK(std::abs(beside.point_m.x - (c.x + 500.0)) < 1e-6);

  // Diagonal, ending 50 m short of the face along its normal at 60 degrees.
  const Vec2 n60 = polar(1.0, std::numbers::pi / 3.0);
  const Proximity toward = field.nearest_along(c + n60 * 1500.0, c + n60 * 550.0, kInf, kMaskObstacles);
  CHECK(toward.distance_m == Approx(50.0).margin(kTol));

  // Both ends 300 m clear of the hexagon, the middle straight through it.
  const Proximity through = field.nearest_along(c + Vec2{-800.0, 0.0}, c + Vec2{800.0, 0.0});
  CHECK(through.contact);
  CHECK(through.distance_m == 0.0);
  CHECK(through.kind == ThreatKind::obstacle);
  CHECK(through.cell == Cell{2, 2});
  CHECK(through.point_m == c);
  CHECK(field.nearest(c + Vec2{-800.0, 0.0}).distance_m == Approx(300.0).margin(kTol));

  // A degenerate segment is the point query.
  const Proximity dot = field.nearest_along(c + Vec2{700.0, 0.0}, c + Vec2{700.0, 0.0}, kInf, kMaskObstacles);
  CHECK(dot.distance_m == Approx(200.0).margin(kTol));
}

TEST_CASE("pop-ups: distance to a pop-up disk is |p - c| - r", "[threat_field]") {
  const Map map = free_map(Layout::hex, 20, 20, 1000.0);
  ThreatField field(map, 4);
  const Vec2 q{8000.0, 8000.0};
  field.set_popup(2, q, 800.0);
  CHECK(field.popup_active(2));
  CHECK_FALSE(field.popup_active(0));
  CHECK(field.active_popup_count() == 1);
  for (int k = 0; k < 8; ++k) {
    const Vec2 p = q + polar(1500.0, 0.3 + k * std::numbers::pi / 4.0);
    const Proximity near = field.nearest(p);
    CHECK(near.kind == ThreatKind::popup);
    CHECK(near.popup_slot == 2);
    CHECK(near.distance_m == Approx(700.0).margin(kTol));
    CHECK(distance(near.point_m, q + polar(800.0, 0.3 + k * std::numbers::pi / 4.0)) < 1e-6);
  }
  const Proximity in = field.nearest(q + Vec2{300.0, -400.0});
  CHECK(in.contact);
  CHECK(in.distance_m == 0.0);
  CHECK(in.kind == ThreatKind::popup);
  CHECK(in.point_m == q);
  // A segment passing the disk at 1000 m from its centre.
  const Proximity pass = field.nearest_along(q + Vec2{-2000.0, 1000.0}, q + Vec2{2000.0, 1000.0});
  CHECK(pass.kind == ThreatKind::popup);
  CHECK(pass.distance_m == Approx(200.0).margin(kTol));
  const Proximity cross = field.nearest_along(q + Vec2{-2000.0, 100.0}, q + Vec2{2000.0, 100.0});
  CHECK(cross.contact);
  CHECK(cross.kind == ThreatKind::popup);
}

TEST_CASE("moved and resized pop-ups are found at their new place (computeAABB/update pitfall)", "[threat_field]") {
  const Map map = free_map(Layout::hex, 30, 30, 1000.0);
  ThreatField field(map, 8);
  const Vec2 p{15000.0, 13000.0};
  // Slot 0 stays 1000 m away; slot 5 moves. If a stale leaf box were left in the tree, the
  // search would prune slot 5 behind slot 0 and answer 900.
  field.set_popup(0, p + Vec2{1000.0, 0.0}, 100.0);
  field.set_popup(5, p + Vec2{0.0, 5000.0}, 100.0);
  auto check = [&](int slot, double expected) {
    const Proximity near = field.nearest(p, kInf, kMaskPopups);
    CHECK(near.popup_slot == slot);
    CHECK(near.distance_m == Approx(expected).margin(kTol));
  };
  check(0, 900.0);
  field.set_popup(5, p + Vec2{0.0, -300.0}, 100.0);  // moved close
  check(5, 200.0);
  field.set_popup(5, p + Vec2{2.0e6, 2.0e6}, 100.0);  // far away
  check(0, 900.0);
  field.set_popup(5, p + Vec2{0.0, -300.0}, 100.0);  // and back
  check(5, 200.0);
  field.set_popup(5, p + Vec2{0.0, 5000.0}, 100.0);
  check(0, 900.0);
  field.set_popup(5, p + Vec2{0.0, 5000.0}, 4800.0);  // grown in place
  check(5, 200.0);
  field.set_popup(5, p + Vec2{0.0, 5000.0}, 4000.0);  // shrunk in place
  check(0, 900.0);
  field.set_popup(5, p + Vec2{0.0, 5000.0}, 4950.0);
  check(5, 50.0);
  CHECK(field.active_popup_count() == 2);
}

TEST_CASE("remove_popup and clear_popups make pop-ups vanish", "[threat_field]") {
  const Map map = free_map(Layout::hex, 20, 20, 1000.0);
  ThreatField field(map, 3);
  const Vec2 p{9000.0, 9000.0};
  field.set_popup(0, p + Vec2{500.0, 0.0}, 100.0);
  field.set_popup(1, p + Vec2{0.0, 2000.0}, 100.0);
  CHECK(field.nearest(p, kInf, kMaskPopups).popup_slot == 0);
  field.remove_popup(0);
  CHECK_FALSE(field.popup_active(0));
  CHECK(field.active_popup_count() == 1);
  const Proximity next = field.nearest(p, kInf, kMaskPopups);
  CHECK(next.popup_slot == 1);
  CHECK(next.distance_m == Approx(1900.0).margin(kTol));
  // Inside a removed pop-up is no contact.
  const Proximity gone = field.nearest(p + Vec2{500.0, 0.0}, kInf, kMaskPopups);
  CHECK_FALSE(gone.contact);
  CHECK(gone.popup_slot == 1);
  field.remove_popup(0);  // twice is harmless
  CHECK(field.active_popup_count() == 1);
  field.clear_popups();
  CHECK(field.active_popup_count() == 0);
  const Proximity none = field.nearest(p, kInf, kMaskPopups);
  CHECK(none.kind == ThreatKind::none);
  CHECK(none.distance_m == kInf);
  CHECK(none.popup_slot == -1);
  // Reactivating a slot brings it back.
  field.set_popup(0, p + Vec2{500.0, 0.0}, 100.0);
  CHECK(field.nearest(p, kInf, kMaskPopups).distance_m == Approx(400.0).margin(kTol));
}

TEST_CASE("the mask filters kinds", "[threat_field]") {
  Map map = free_map(Layout::hex, 5, 5, 1000.0);
  map.set_obstacle({2, 2});
  ThreatField field(map, 2);
  const Vec2 c = map.grid().center({2, 2});
  field.set_popup(1, c + Vec2{-1500.0, 0.0}, 200.0);
  const Vec2 p = c + Vec2{-800.0, 0.0};  // 300 m from the hexagon, 500 m from the pop-up
  CHECK(field.nearest(p).kind == ThreatKind::obstacle);
  CHECK(field.nearest(p, kInf, kMaskObstacles).distance_m == Approx(300.0).margin(kTol));
  const Proximity popup = field.nearest(p, kInf, kMaskPopups);
  CHECK(popup.kind == ThreatKind::popup);
  CHECK(popup.distance_m == Approx(500.0).margin(kTol));
  const Proximity boundary = field.nearest(p, kInf, kMaskBoundary);
  CHECK(boundary.kind == ThreatKind::boundary);
  // p = (1200, 1732). The west ring cell (2, -1)'s face (x = -500) is 1700 m away, but the odd
  // ring cells (1, -1) and (3, -1) reach x = 0: their corners (0, 1732 -+ r), r the
  // circumradius, are nearer.
  CHECK(boundary.distance_m == Approx(std::hypot(1200.0, 1000.0 / std::sqrt(3.0))).margin(kTol));
  CHECK((boundary.cell == Cell{1, -1} || boundary.cell == Cell{3, -1}));
  const Proximity terrain = field.nearest(p, kInf, kMaskTerrain);
  CHECK(terrain.kind == ThreatKind::obstacle);
  const Proximity nothing = field.nearest(p, kInf, 0);
  CHECK(nothing.kind == ThreatKind::none);
  CHECK(nothing.distance_m == kInf);
  // Contacts are masked too.
  CHECK_FALSE(field.nearest(c, kInf, kMaskBoundary | kMaskPopups).contact);
  CHECK(field.nearest_along(c + Vec2{-800.0, 0.0}, c + Vec2{800.0, 0.0}, kInf, kMaskPopups).kind == ThreatKind::popup);
}

TEST_CASE("range pruning: nothing within range gives kind none and distance = range", "[threat_field]") {
  Map map = free_map(Layout::hex, 9, 9, 1000.0);
  map.set_obstacle({4, 4});
  ThreatField field(map, 2);
  field.set_popup(0, {1000.0, 6000.0}, 300.0);
  const Vec2 c = map.grid().center({4, 4});
  const Vec2 p = c + Vec2{900.0, 0.0};  // 400 m from the hexagon
  const Proximity out = field.nearest(p, 300.0);
  CHECK(out.kind == ThreatKind::none);
  CHECK(out.distance_m == 300.0);
  CHECK_FALSE(out.contact);
  CHECK(field.nearest(p, 399.999).kind == ThreatKind::none);
  const Proximity in = field.nearest(p, 400.001);
  CHECK(in.kind == ThreatKind::obstacle);
  CHECK(in.distance_m == Approx(400.0).margin(kTol));
  const Proximity seg = field.nearest_along(p, p + Vec2{0.0, 25.0}, 300.0);
  CHECK(seg.kind == ThreatKind::none);
  CHECK(seg.distance_m == 300.0);
  // Contact is found whatever the range, even zero.
  CHECK(field.nearest(c, 0.0).contact);
  CHECK(field.nearest(c, 1e-9).kind == ThreatKind::obstacle);
}

TEST_CASE("DistanceResult is cleared between queries (update() only lowers min_distance)", "[threat_field]") {
  Map map = free_map(Layout::hex, 9, 9, 1000.0);
  map.set_obstacle({4, 4});
  ThreatField field(map, 1);
  const Vec2 c = map.grid().center({4, 4});
  CHECK(field.nearest(c + Vec2{550.0, 0.0}, kInf, kMaskObstacles).distance_m == Approx(50.0).margin(kTol));
  CHECK(field.nearest(c + Vec2{900.0, 0.0}, kInf, kMaskObstacles).distance_m == Approx(400.0).margin(kTol));
  // A contact leaves min_distance <= 0, which FCL takes as "already satisfied" and skips pairs.
  CHECK(field.nearest(c, kInf, kMaskObstacles).contact);
  const Proximity after = field.nearest(c + Vec2{900.0, 0.0}, kInf, kMaskObstacles);
  CHECK_FALSE(after.contact);
  CHECK(after.distance_m == Approx(400.0).margin(kTol));
  field.set_popup(0, c + Vec2{0.0, 2000.0}, 100.0);
  CHECK(field.nearest_along(c + Vec2{-800.0, 0.0}, c + Vec2{800.0, 0.0}).contact);
  CHECK(field.nearest_along(c + Vec2{-800.0, 1000.0}, c + Vec2{800.0, 1000.0}, kInf, kMaskPopups).distance_m ==
        Approx(900.0).margin(kTol));
}

TEST_CASE("penetrating queries never abort and report contact (GST_INDEP must stay unsigned)", "[threat_field]") {
  // docs/platform.md: GST_INDEP with enable_signed_distance asserts inside FCL for most shape
  // pairs, taking the process down. Every penetrating pair kind is exercised here.
  for (Layout layout : {Layout::hex, Layout::square8}) {
    Map map = random_map(layout, 10, 10, 1000.0, 0.4, 7);
    ThreatField field(map, 4);
    Rng rng(11);
    for (int s = 0; s < 4; ++s) field.set_popup(s, {rng.uniform(0.0, 9000.0), rng.uniform(0.0, 8000.0)}, 600.0);
    const Grid& g = map.grid();
    int contacts = 0;
    for (int i = 0; i < 300; ++i) {
      const Cell cell{rng.below(12) - 1, rng.below(12) - 1};
      const bool blocked = !g.contains(cell) || !map.is_free(cell);
      const Vec2 p = g.center(cell) + Vec2{rng.uniform(-200.0, 200.0), rng.uniform(-200.0, 200.0)};
      const Proximity pp = field.nearest(p);
      const Proximity ps = field.nearest_along(p - Vec2{30.0, 10.0}, p + Vec2{30.0, 10.0});
      if (blocked) {
        CHECK(pp.contact);
        CHECK(ps.contact);
      }
      contacts += pp.contact ? 1 : 0;
      if (pp.contact) CHECK(pp.distance_m == 0.0);
    }
    CHECK(contacts > 100);
  }
}

TEST_CASE("brute force: random hex map, points and segments vs analytic polygons", "[threat_field]") {
  const Map map = random_map(Layout::hex, 12, 12, 1000.0, 0.25, 2024);
  ThreatField field(map);
  const Analytic truth(map);
  const Grid& g = map.grid();
  CHECK(field.obstacle_count() + field.boundary_count() == static_cast<int>(truth.polys.size()));
  // Two cells beyond the grid on every side: inside the ring and outside it too.
  const Vec2 lo = g.min_corner_m() - Vec2{2000.0, 2000.0};
  const Vec2 hi = g.max_corner_m() + Vec2{2000.0, 2000.0};
  Rng rng(99);
  double worst = 0.0;
  int contacts = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec2 p{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
    const double expected = truth.point(p);
    const Proximity got = field.nearest(p);
    INFO("point " << p.x << ", " << p.y);
    CHECK(got.contact == (expected == 0.0));
    CHECK(got.distance_m == Approx(expected).margin(kTol));
    worst = std::max(worst, std::abs(got.distance_m - expected));
    contacts += got.contact ? 1 : 0;
    // The reported nearest point lies on the reported thing at the reported distance.
    if (!got.contact) CHECK(distance(p, got.point_m) == Approx(expected).margin(kTol));
  }
  // Far inside kTol: a regression guard on the GJK tolerance (FCL's default 1e-6 gives ~5e-4 m).
  CHECK(worst < 1e-8);
  CHECK(contacts > 50);
  worst = 0.0;
  contacts = 0;
  for (int i = 0; i < 200; ++i) {
    const Vec2 a{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
    const Vec2 b = a + polar(rng.uniform(1.0, 3000.0), rng.uniform(-std::numbers::pi, std::numbers::pi));
    const double expected = truth.segment(a, b);
    const Proximity got = field.nearest_along(a, b);
    INFO("segment " << a.x << ", " << a.y << " -> " << b.x << ", " << b.y);
    CHECK(got.contact == (expected == 0.0));
    CHECK(got.distance_m == Approx(expected).margin(kTol));
    worst = std::max(worst, std::abs(got.distance_m - expected));
    contacts += got.contact ? 1 : 0;
  }
  CHECK(worst < 1e-8);
  CHECK(contacts > 20);
}

TEST_CASE("brute force: square8 map, points and segments vs analytic squares", "[threat_field]") {
  const Map map = random_map(Layout::square8, 10, 10, 500.0, 0.25, 5);
  ThreatField field(map);
  const Analytic truth(map);
  const Grid& g = map.grid();
  const Vec2 lo = g.min_corner_m() - Vec2{1000.0, 1000.0};
  const Vec2 hi = g.max_corner_m() + Vec2{1000.0, 1000.0};
  Rng rng(3);
  for (int i = 0; i < 300; ++i) {
    const Vec2 p{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
    const double expected = truth.point(p);
    const Proximity got = field.nearest(p);
    CHECK(got.contact == (expected == 0.0));
    CHECK(got.distance_m == Approx(expected).margin(kTol));
    const Vec2 b = p + polar(rng.uniform(1.0, 1500.0), rng.uniform(-std::numbers::pi, std::numbers::pi));
    const double seg_expected = truth.segment(p, b);
    const Proximity seg = field.nearest_along(p, b);
    CHECK(seg.contact == (seg_expected == 0.0));
    CHECK(seg.distance_m == Approx(seg_expected).margin(kTol));
  }
}

TEST_CASE("brute force: pop-ups vs analytic disks, with and without range", "[threat_field]") {
  const Map map = free_map(Layout::hex, 30, 30, 1000.0);
  ThreatField field(map, 10);
  Rng rng(17);
  std::vector<std::pair<Vec2, double>> disks;
  for (int s = 0; s < 10; ++s) {
    disks.push_back({{rng.uniform(2000.0, 27000.0), rng.uniform(2000.0, 23000.0)}, rng.uniform(100.0, 1500.0)});
    field.set_popup(s, disks.back().first, disks.back().second);
  }
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    const Vec2 a{rng.uniform(1000.0, 28000.0), rng.uniform(1000.0, 24000.0)};
    const Vec2 b = a + polar(rng.uniform(1.0, 2000.0), rng.uniform(-std::numbers::pi, std::numbers::pi));
    double point_expected = kInf;
    double seg_expected = kInf;
    for (const auto& [c, r] : disks) {
      point_expected = std::min(point_expected, std::max(0.0, distance(a, c) - r));
      seg_expected = std::min(seg_expected, std::max(0.0, point_segment(c, a, b) - r));
    }
    const Proximity pt = field.nearest(a, kInf, kMaskPopups);
    CHECK(pt.contact == (point_expected == 0.0));
    CHECK(pt.distance_m == Approx(point_expected).margin(kTol));
    const Proximity seg = field.nearest_along(a, b, kInf, kMaskPopups);
    CHECK(seg.contact == (seg_expected == 0.0));
    CHECK(seg.distance_m == Approx(seg_expected).margin(kTol));
    worst = std::max({worst, std::abs(pt.distance_m - point_expected), std::abs(seg.distance_m - seg_expected)});
    // With a range the answer is the same when within it, else range and none.
    const double range = 500.0;
    const Proximity ranged = field.nearest_along(a, b, range, kMaskPopups);
    if (seg_expected < range - kTol) {
      CHECK(ranged.distance_m == Approx(seg_expected).margin(kTol));
      CHECK(ranged.kind == ThreatKind::popup);
    } else if (seg_expected > range + kTol) {
      CHECK(ranged.distance_m == range);
      CHECK(ranged.kind == ThreatKind::none);
    }
  }
  CHECK(worst < 1e-8);  // FCL's default tolerance gave ~6e-3 m on curved shapes
}

TEST_CASE("query_count counts broadphase queries", "[threat_field]") {
  const Map map = free_map(Layout::hex, 5, 5, 1000.0);
  ThreatField field(map, 2);
  CHECK(field.query_count() == 0);
  field.nearest({1000.0, 1000.0});
  CHECK(field.query_count() == 1);  // no active pop-up: the pop-up manager is not asked
  field.set_popup(0, {3000.0, 3000.0}, 100.0);
  field.nearest({1000.0, 1000.0});
  CHECK(field.query_count() == 3);
  field.nearest_along({1000.0, 1000.0}, {1100.0, 1000.0}, kInf, kMaskPopups);
  CHECK(field.query_count() == 4);
  field.nearest({1000.0, 1000.0}, kInf, 0);
  CHECK(field.query_count() == 4);
}

TEST_CASE("a moved ThreatField keeps answering", "[threat_field]") {
  Map map = free_map(Layout::hex, 5, 5, 1000.0);
  map.set_obstacle({2, 2});
  ThreatField a(map, 1);
  a.set_popup(0, {0.0, 5000.0}, 100.0);
  ThreatField b(std::move(a));
  const Vec2 c = map.grid().center({2, 2});
  CHECK(b.nearest(c + Vec2{700.0, 0.0}).distance_m == Approx(200.0).margin(kTol));
  ThreatField d(free_map(Layout::hex, 3, 3, 1000.0));
  d = std::move(b);
  CHECK(d.obstacle_count() == 1);
  CHECK(d.active_popup_count() == 1);
  CHECK(d.nearest(c + Vec2{700.0, 0.0}).distance_m == Approx(200.0).margin(kTol));
}
