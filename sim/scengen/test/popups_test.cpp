#include "hexnav/scengen/popups.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/mission_planner/exact.hpp"

using namespace hexnav;
using hexnav::scengen::PopupPlacement;

namespace {

std::filesystem::path source_dir() {
  if (const char* env = std::getenv("HEXNAV_SOURCE_DIR")) return env;
  // Run by hand, outside ctest: this file is sim/scengen/test/popups_test.cpp.
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().parent_path();
}

Scenario load(const std::string& file) {
  auto s = load_scenario(source_dir() / "sim" / "scenarios" / file);
  if (!s.ok()) FAIL(s.error().to_string());
  return std::move(s).value();
}

std::vector<Cell> optimum(const Scenario& s) {
  const EdgeCosts costs(s.map, s.cost_model());
  const planner::Plan plan = planner::plan_exact({&s.map, &costs, s.start, s.goal});
  REQUIRE(plan.status == planner::Status::ok);
  return plan.cells;
}

std::vector<Popup> place_ok(const Scenario& s, const std::vector<Cell>& path, const PopupPlacement& p, std::uint64_t seed) {
  auto r = scengen::place_popups(s, path, p, seed);
  if (!r.ok()) FAIL(r.error().to_string());
  return std::move(r).value();
}

// The path as the tests see it, computed here independently of popups.cpp.
struct TestPath {
  std::vector<Vec2> pts;
  std::vector<double> arc;

  TestPath(const Grid& g, const std::vector<Cell>& cells) {
    for (const Cell c : cells) {
      pts.push_back(g.center(c));
      arc.push_back(arc.empty() ? 0.0 : arc.back() + distance(pts[pts.size() - 2], pts.back()));
    }
  }
  double length() const { return arc.back(); }

  // Distance from c to the part of the path between arc lengths s0 and s1.
  double distance_to_stretch(Vec2 c, double s0, double s1) const {
    double best = 1e300;
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const double len = arc[k + 1] - arc[k];
      if (len == 0.0 || arc[k + 1] < s0 || arc[k] > s1) continue;
      const double t0 = std::clamp((s0 - arc[k]) / len, 0.0, 1.0);
      const double t1 = std::clamp((s1 - arc[k]) / len, 0.0, 1.0);
      const Vec2 a = pts[k] + (pts[k + 1] - pts[k]) * t0;
      const Vec2 b = pts[k] + (pts[k + 1] - pts[k]) * t1;
      const Vec2 ab = b - a;
      const double l2 = ab.dot(ab);
      const double t = l2 == 0.0 ? 0.0 : std::clamp((c - a).dot(ab) / l2, 0.0, 1.0);
      best = std::min(best, distance(c, a + ab * t));
    }
    return best;
  }

  // First arc length within r of c: the first segment that comes close enough, then bisection
  // between its start and its closest point (distance along a segment is convex).
  double entry(Vec2 c, double r) const {
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const Vec2 a = pts[k];
      const Vec2 ab = pts[k + 1] - a;
      const double l2 = ab.dot(ab);
      if (distance(a, c) <= r) return arc[k];
      if (l2 == 0.0) continue;
      const double tc = std::clamp((c - a).dot(ab) / l2, 0.0, 1.0);
      if (distance(a + ab * tc, c) > r) continue;
      double lo = 0.0;
      double hi = tc;
      for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (lo + hi);
        (distance(a + ab * mid, c) <= r ? hi : lo) = mid;
      }
      return arc[k] + hi * (arc[k + 1] - arc[k]);
    }
    return -1.0;
  }
};

void check_rules(const Scenario& s, const std::vector<Cell>& path, const PopupPlacement& p, const std::vector<Popup>& pops) {
  const Grid& g = s.map.grid();
  const double sp = g.spacing_m();
  const TestPath line(g, path);
  const double L = line.length();
  const double round_tol = 0.75;  // centres and radii are rounded to whole metres at 1000 m
  REQUIRE(static_cast<int>(pops.size()) == p.count);
  for (std::size_t i = 0; i < pops.size(); ++i) {
    const Popup& q = pops[i];
    INFO("pop-up " << q.name << " centre " << q.center_m.x << ", " << q.center_m.y << " r " << q.radius_m << " appear "
                   << q.appear_s);
    CHECK(q.name == "popup-" + std::to_string(i + 1));
    if (i > 0) CHECK(q.appear_s >= pops[i - 1].appear_s);
    CHECK(q.radius_m >= p.radius_min_frac * sp - round_tol);
    CHECK(q.radius_m <= p.radius_max_frac * sp + round_tol);
    CHECK(std::round(q.radius_m) == q.radius_m);
    CHECK(line.distance_to_stretch(q.center_m, p.along_min_frac * L, p.along_max_frac * L) <=
          p.lateral_max_frac * sp + round_tol);
    const double ds = distance(q.center_m, g.center(s.start));
    const double dg = distance(q.center_m, g.center(s.goal));
    CHECK(ds >= q.radius_m + p.endpoint_clearance_frac * sp);
    CHECK(dg >= q.radius_m + p.endpoint_clearance_frac * sp);
    CHECK(ds > q.radius_m);
    CHECK(dg > q.radius_m);
    for (std::size_t j = 0; j < i; ++j) CHECK(distance(q.center_m, pops[j].center_m) >= p.min_separation_frac * sp);

    const double entry = line.entry(q.center_m, q.radius_m);
    REQUIRE(entry >= 0.0);  // the disk lies across the path
    CHECK(q.appear_s >= 0.0);
    CHECK(std::abs(q.appear_s * 10.0 - std::round(q.appear_s * 10.0)) < 1e-9);
    // Where a vehicle flying the path at cruise speed is when the pop-up appears: still at least
    // the lead short of the disk (or at the start, for a pop-up there from take-off), and not
    // more than the longest lead plus the 0.1 s rounding.
    const double gap = entry - q.appear_s * p.cruise_speed_mps;
    CHECK(gap >= std::min(p.lead_min_s * p.cruise_speed_mps, entry) - 1e-6);
    CHECK(gap <= (p.lead_max_s + 0.1) * p.cruise_speed_mps + 1e-6);
  }
  // The scenario with these pop-ups is still a valid file.
  Scenario with = s;
  with.popups = pops;
  const auto back = parse_scenario(to_yaml(with), "placed.yaml");
  if (!back.ok()) FAIL(back.error().to_string());
  CHECK(back->popups.size() == pops.size());
}

}  // namespace

TEST_CASE("pop-up placement is deterministic in the seed", "[scengen][popups]") {
  const Scenario s = load("terrain-20.yaml");
  const std::vector<Cell> path = optimum(s);
  PopupPlacement p;
  p.count = 3;
  const auto a = place_ok(s, path, p, 11);
  const auto b = place_ok(s, path, p, 11);
  const auto c = place_ok(s, path, p, 12);
  REQUIRE(a.size() == 3);
  const auto same = [](const std::vector<Popup>& x, const std::vector<Popup>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i].name != y[i].name || !(x[i].center_m == y[i].center_m) || x[i].radius_m != y[i].radius_m ||
          x[i].appear_s != y[i].appear_s) {
        return false;
      }
    }
    return true;
  };
  CHECK(same(a, b));
  CHECK_FALSE(same(a, c));
}

TEST_CASE("placed pop-ups follow every rule on the terrain maps' optimum paths", "[scengen][popups]") {
  for (const char* file : {"terrain-20.yaml", "terrain-30.yaml", "u-trap-20-square8.yaml"}) {
    const Scenario s = load(file);
    const std::vector<Cell> path = optimum(s);
    for (const int n : {0, 1, 2, 4, 6}) {
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        INFO(file << " count " << n << " seed " << seed);
        PopupPlacement p;
        p.count = n;
        check_rules(s, path, p, place_ok(s, path, p, seed));
      }
    }
  }
}

TEST_CASE("placement honours non-default parameters", "[scengen][popups]") {
  const Scenario s = load("terrain-30.yaml");
  const std::vector<Cell> path = optimum(s);
  PopupPlacement p;
  p.count = 10;
  p.radius_min_frac = 0.8;
  p.radius_max_frac = 1.2;
  p.along_min_frac = 0.1;
  p.along_max_frac = 0.95;
  p.lateral_max_frac = 1.5;  // beyond the radius: draws whose disk misses the path are redrawn
  p.cruise_speed_mps = 80.0;
  p.lead_min_s = 5.0;
  p.lead_max_s = 5.0;
  p.min_separation_frac = 2.0;
  p.endpoint_clearance_frac = 0.5;
  for (std::uint64_t seed = 100; seed < 110; ++seed) {
    INFO("seed " << seed);
    check_rules(s, path, p, place_ok(s, path, p, seed));
  }
}

TEST_CASE("a path too short for the pop-ups is an error that says why", "[scengen][popups]") {
  const Scenario s = load("terrain-20.yaml");
  const std::vector<Cell> path = optimum(s);
  PopupPlacement p;

  // Two cells from the start: every centre is within the start's clearance.
  const std::vector<Cell> stub(path.begin(), path.begin() + 2);
  const auto r1 = scengen::place_popups(s, stub, p, 1);
  REQUIRE_FALSE(r1.ok());
  CHECK(r1.error().where == "path");
  CHECK_THAT(r1.error().what, Catch::Matchers::Contains("too near the start or goal"));

  // Room for a few, not for sixteen 1.5 spacings apart.
  p.count = 16;
  const auto r2 = scengen::place_popups(s, path, p, 1);
  REQUIRE_FALSE(r2.ok());
  CHECK(r2.error().where == "path");
  CHECK_THAT(r2.error().what, Catch::Matchers::Contains("of 16"));
  CHECK_THAT(r2.error().what, Catch::Matchers::Contains("too near another pop-up"));

  p.count = 1;
  CHECK(scengen::place_popups(s, std::vector<Cell>{}, p, 1).error().where == "path");
  CHECK(scengen::place_popups(s, std::vector<Cell>{s.start, s.start}, p, 1).error().where == "path");
  CHECK(scengen::place_popups(s, std::vector<Cell>{s.start, Cell{-1, 0}}, p, 1).error().where == "path");
  p.count = 0;
  const auto none = scengen::place_popups(s, std::vector<Cell>{}, p, 1);
  REQUIRE(none.ok());
  CHECK(none->empty());
}

TEST_CASE("bad placement parameters are rejected by name", "[scengen][popups]") {
  const Scenario s = load("terrain-20.yaml");
  const std::vector<Cell> path = optimum(s);
  CHECK(scengen::validate(PopupPlacement{}).ok());
  const auto rejected = [&](auto change, const char* field) {
    PopupPlacement p;
    change(p);
    const auto v = scengen::validate(p);
    REQUIRE_FALSE(v.ok());
    CHECK(v.error().where == field);
    const auto r = scengen::place_popups(s, path, p, 1);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().where == field);
  };
  rejected([](PopupPlacement& p) { p.count = -1; }, "count");
  rejected([](PopupPlacement& p) { p.count = 17; }, "count");
  rejected([](PopupPlacement& p) { p.radius_min_frac = 0.0; }, "radius_min_frac");
  rejected([](PopupPlacement& p) { p.radius_max_frac = 0.1; }, "radius_min_frac");
  rejected([](PopupPlacement& p) { p.radius_max_frac = std::nan(""); }, "radius_min_frac");
  rejected([](PopupPlacement& p) { p.along_min_frac = -0.1; }, "along_min_frac");
  rejected([](PopupPlacement& p) { p.along_max_frac = 1.5; }, "along_min_frac");
  rejected([](PopupPlacement& p) { p.along_min_frac = 0.9; }, "along_min_frac");
  rejected([](PopupPlacement& p) { p.lateral_max_frac = -0.1; }, "lateral_max_frac");
  rejected([](PopupPlacement& p) { p.cruise_speed_mps = 0.0; }, "cruise_speed_mps");
  rejected([](PopupPlacement& p) { p.cruise_speed_mps = HUGE_VAL; }, "cruise_speed_mps");
  rejected([](PopupPlacement& p) { p.lead_min_s = -1.0; }, "lead_min_s");
  rejected([](PopupPlacement& p) { p.lead_max_s = 5.0; }, "lead_min_s");
  rejected([](PopupPlacement& p) { p.min_separation_frac = -1.0; }, "min_separation_frac");
  rejected([](PopupPlacement& p) { p.endpoint_clearance_frac = std::nan(""); }, "endpoint_clearance_frac");
}
