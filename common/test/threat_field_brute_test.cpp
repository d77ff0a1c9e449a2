// The threat field against analytic geometry on random maps, points and segments (brute force),
// and its bookkeeping (query counts, moves).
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
