// The threat field (threat_field.cpp): each query kind and each FCL pitfall (docs/platform.md) has its
// own named case. The brute-force cross-checks are in threat_field_brute_test.cpp.
#include "threat_field_test_support.hpp"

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
using namespace hexnav::threat_field_test;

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
