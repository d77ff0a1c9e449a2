// Shared by threat_field_test.cpp and threat_field_brute_test.cpp: analytic distances to
// hexagons, squares and disks (the reference the FCL answers are checked against), and maps.
#pragma once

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

namespace hexnav::threat_field_test {


inline constexpr double kInf = std::numeric_limits<double>::infinity();
// FCL's separated distances are exact up to rounding (threat_field.cpp: GJK tolerance).
inline constexpr double kTol = 1e-6;

// --- Independent 2-D geometry: the answers FCL must reproduce. ---

inline double point_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return distance(p, a + ab * t);
}

// Proper or touching intersection of segments ab and cd.
inline bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const auto orient = [](Vec2 o, Vec2 p, Vec2 q) { return (p - o).cross(q - o); };
  const double d1 = orient(c, d, a);
  const double d2 = orient(c, d, b);
  const double d3 = orient(a, b, c);
  const double d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return point_segment(a, c, d) == 0.0 || point_segment(b, c, d) == 0.0 || point_segment(c, a, b) == 0.0 ||
         point_segment(d, a, b) == 0.0;
}

inline double segment_segment(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b), point_segment(d, a, b)});
}

struct Polygon {
  std::array<Vec2, 6> v{};
  int n = 0;
};

inline Polygon cell_polygon(const Grid& g, Cell c) { return {g.corners(c), g.corner_count()}; }

// Counter-clockwise convex polygon.
inline bool inside(Vec2 p, const Polygon& poly) {
  for (int i = 0; i < poly.n; ++i) {
    if ((poly.v[(i + 1) % poly.n] - poly.v[i]).cross(p - poly.v[i]) < 0.0) return false;
  }
  return true;
}

inline double point_polygon(Vec2 p, const Polygon& poly) {
  if (inside(p, poly)) return 0.0;
  double best = kInf;
  for (int i = 0; i < poly.n; ++i) best = std::min(best, point_segment(p, poly.v[i], poly.v[(i + 1) % poly.n]));
  return best;
}

inline double segment_polygon(Vec2 a, Vec2 b, const Polygon& poly) {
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

inline Map free_map(Layout layout, int rows, int cols, double spacing) { return Map(Grid(layout, rows, cols, spacing)); }

inline Map random_map(Layout layout, int rows, int cols, double spacing, double fraction, std::uint64_t seed) {
  Map map = free_map(layout, rows, cols, spacing);
  Rng rng(seed);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (rng.uniform01() < fraction) map.set_obstacle({r, c});
    }
  }
  return map;
}

inline Vec2 polar(double length, double angle_rad) { return {length * std::cos(angle_rad), length * std::sin(angle_rad)}; }


}  // namespace hexnav::threat_field_test
