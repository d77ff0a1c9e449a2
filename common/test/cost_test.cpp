#include "hexnav/common/cost.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace hexnav;

namespace {

// Length inside the disk by fine sampling of the segment.
double sampled_chord(Vec2 a, Vec2 b, Vec2 c, double r, int n = 200'000) {
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    const Vec2 p = a + (b - a) * ((i + 0.5) / n);
    inside += distance(p, c) <= r;
  }
  return distance(a, b) * inside / n;
}

ThreatZone zone(Vec2 c, double r, double e) { return {"z", c, r, UncertainDistribution::constant(e)}; }

}  // namespace

TEST_CASE("chord lengths are exact", "[cost]") {
  const Vec2 c{0, 0};
  CHECK(chord_length_in_disk({-5, 0}, {5, 0}, c, 2.0) == Approx(4.0));          // through the centre
  CHECK(chord_length_in_disk({-5, 1}, {5, 1}, c, 2.0) == Approx(2 * std::sqrt(3.0)));
  CHECK(chord_length_in_disk({-5, 2}, {5, 2}, c, 2.0) == Approx(0.0).margin(1e-12));  // tangent
  CHECK(chord_length_in_disk({-5, 3}, {5, 3}, c, 2.0) == 0.0);                  // miss
  CHECK(chord_length_in_disk({0, 0}, {5, 0}, c, 2.0) == Approx(2.0));           // starts inside
  CHECK(chord_length_in_disk({-1, 0}, {1, 0}, c, 2.0) == Approx(2.0));          // all inside
  CHECK(chord_length_in_disk({3, 0}, {5, 0}, c, 2.0) == 0.0);                   // on the line, outside
  CHECK(chord_length_in_disk({1, 1}, {1, 1}, c, 2.0) == 0.0);                   // degenerate
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10, 10), ur(0.5, 6);
  for (int k = 0; k < 200; ++k) {
    const Vec2 a{u(rng), u(rng)}, b{u(rng), u(rng)}, cc{u(rng), u(rng)};
    const double r = ur(rng);
    CHECK(chord_length_in_disk(a, b, cc, r) == Approx(sampled_chord(a, b, cc, r)).margin(2e-3));
  }
}

TEST_CASE("segment and polyline cost F = k1 f + k2 C in km", "[cost]") {
  const CostModel m({zone({0, 0}, 1000, 2.0), zone({3000, 0}, 500, 4.0)}, {0.5, 2.0});
  const auto s = m.segment({-2000, 0}, {4000, 0});
  CHECK(s.length_km == Approx(6.0));
  CHECK(s.threat == Approx(2.0 * 2.0 + 4.0 * 1.0));
  CHECK(s.cost == Approx(0.5 * 8.0 + 2.0 * 6.0));
  const std::vector<Vec2> pts{{-2000, 0}, {0, 0}, {1000, 1000}, {4000, 0}};
  const auto p = m.polyline(pts);
  CostBreakdown sum;
  for (std::size_t i = 1; i < pts.size(); ++i) sum += m.segment(pts[i - 1], pts[i]);
  CHECK(p.cost == Approx(sum.cost));
  CHECK(p.length_km == Approx(2.0 + std::sqrt(2.0) + std::sqrt(10.0)));
}

TEST_CASE("edge costs cover every allowed move and only those", "[cost]") {
  Map map(Grid(Layout::hex, 6, 6, 1000.0));
  map.set_obstacle({2, 2});
  const CostModel m({zone({2000, 2000}, 1500, 1.5)}, {});
  const EdgeCosts e(map, m);
  const Grid& g = map.grid();
  for (int i = 0; i < g.cell_count(); ++i) {
    for (int d = 0; d < 6; ++d) {
      const auto to = map.is_free(i) ? map.step(g.cell(i), d) : std::nullopt;
      if (!to) {
        CHECK(std::isinf(e.edge(i, d)));
      } else {
        CHECK(e.edge(i, d) == Approx(m.segment(g.center(g.cell(i)), g.center(*to)).cost));
        CHECK(e.edge(i, d) >= 1.0 - 1e-12);  // at least one km of length
      }
    }
  }
  CHECK(e.min_edge() == Approx(1.0));
}
