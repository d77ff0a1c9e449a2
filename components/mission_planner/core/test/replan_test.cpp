// replan_around: what a pop-up closes (docs/mission-planner.md#replanning).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hexnav/common/path.hpp"
#include "hexnav/mission_planner/replan.hpp"

using namespace hexnav;
using namespace hexnav::planner;

namespace {

double distance_to_segment(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
  return distance(p, a + ab * t);
}

// A 20 x 20 hex map (1 km) walled across row 10 but for one gap cell, (10, 10).
Map walled_map() {
  Map m(Grid(Layout::hex, 20, 20, 1000.0));
  for (int col = 0; col < 20; ++col) {
    if (col != 10) m.set_obstacle({10, col});
  }
  return m;
}

}  // namespace

TEST_CASE("A closed edge is closed both ways, for step, reachability and edge costs", "[replan]") {
  Map m(Grid(Layout::hex, 3, 3, 1000.0));
  const Grid& g = m.grid();
  const Cell a{1, 1};
  const auto b = g.neighbor(a, 0);
  REQUIRE(b);
  m.close_edge(a, 0);
  CHECK_FALSE(m.step(a, 0));
  CHECK_FALSE(m.step(*b, 3));
  CHECK(m.step(a, 1));
  CHECK(m.reachable(a, *b));  // around the closed edge
  CHECK(m.free_count() == 9);
  const EdgeCosts costs(m, CostModel({}, {}));
  CHECK_FALSE(costs.edge(g.index(a), 0) < 1e300);
  CHECK(costs.edge(g.index(a), 1) < 1e300);
  m.close_edge({0, 2}, 0);  // off the grid: ignored
}

TEST_CASE("A pop-up beside a gap leaves the gap open when the flown line keeps radius + inflation", "[replan]") {
  const Map m = walled_map();
  const Grid& g = m.grid();
  const CostModel model({}, {});
  const Cell start{2, 10}, goal{18, 10};
  const Vec2 centre = g.center({10, 11});  // in the wall, beside the gap
  // The gap cell's polygon is 500 m from the centre, the moves through it 866 m or more: a
  // 600 m pop-up with 100 m inflation touches the cell but blocks no move through it.
  const std::vector<Keepout> beside{{centre, 600.0}};
  const ReplanAnswer a = replan_around(m, model, g.center(start), goal, beside, 100.0, exact_planner(), 1);
  INFO(a.plan.message);
  REQUIRE_FALSE(a.plan.cells.empty());
  CHECK(std::find(a.plan.cells.begin(), a.plan.cells.end(), Cell{10, 10}) != a.plan.cells.end());
  for (std::size_t i = 1; i < a.plan.cells.size(); ++i) {
    CHECK(distance_to_segment(g.center(a.plan.cells[i - 1]), g.center(a.plan.cells[i]), centre) >= 700.0);
  }
  // The old rule (every cell the inflated disk touches) would have closed the gap.
  const auto touched = cells_covered(g, centre, 700.0);
  CHECK(std::find(touched.begin(), touched.end(), Cell{10, 10}) != touched.end());

  // 800 m + 100 m reaches the moves through the gap on its side; the far-side moves stay open.
  const std::vector<Keepout> closer{{centre, 800.0}};
  const ReplanAnswer b = replan_around(m, model, g.center(start), goal, closer, 100.0, exact_planner(), 1);
  REQUIRE_FALSE(b.plan.cells.empty());
  for (std::size_t i = 1; i < b.plan.cells.size(); ++i) {
    CHECK(distance_to_segment(g.center(b.plan.cells[i - 1]), g.center(b.plan.cells[i]), centre) >= 900.0);
  }

  // 950 m + 100 m covers the gap cell's centre: a real dead end.
  const std::vector<Keepout> over{{centre, 950.0}};
  const ReplanAnswer c = replan_around(m, model, g.center(start), goal, over, 100.0, exact_planner(), 1);
  CHECK(c.plan.cells.empty());
  CHECK(c.plan.message == "the known pop-ups cut every way to the goal");
}

TEST_CASE("A replan closes a pop-up's cells but not the vehicle's own, and knows a covered goal", "[replan]") {
  const Map m(Grid(Layout::hex, 12, 12, 1000.0));
  const Grid& g = m.grid();
  const CostModel model({}, {});
  const Cell from{5, 5}, goal{10, 10};
  // The vehicle is 300 m from a 250 m pop-up's centre (inside radius + inflation): it may leave.
  const Vec2 p = g.center(from);
  const std::vector<Keepout> near{{p + Vec2{300.0, 0.0}, 250.0}};
  const ReplanAnswer a = replan_around(m, model, p, goal, near, 100.0, exact_planner(), 1);
  REQUIRE(a.from == from);
  REQUIRE_FALSE(a.plan.cells.empty());
  CHECK(a.plan.cells.front() == from);
  for (std::size_t i = 2; i < a.plan.cells.size(); ++i) {
    CHECK(distance_to_segment(g.center(a.plan.cells[i - 1]), g.center(a.plan.cells[i]), near[0].center_m) >= 350.0);
  }
  // Inside a 900 m pop-up, 300 m from its centre: the way out stays open, nothing goes deeper.
  const std::vector<Keepout> around{{p + Vec2{300.0, 0.0}, 900.0}};
  const ReplanAnswer in = replan_around(m, model, p, goal, around, 100.0, exact_planner(), 1);
  INFO(in.plan.message);
  REQUIRE_FALSE(in.plan.cells.empty());
  for (std::size_t i = 2; i < in.plan.cells.size(); ++i) {
    CHECK(distance_to_segment(g.center(in.plan.cells[i - 1]), g.center(in.plan.cells[i]), around[0].center_m) >= 299.0);
  }
  const std::vector<Keepout> on_goal{{g.center(goal) + Vec2{200.0, 0.0}, 300.0}};
  const ReplanAnswer b = replan_around(m, model, p, goal, on_goal, 100.0, exact_planner(), 1);
  CHECK(b.plan.cells.empty());
  CHECK(b.plan.message == "a pop-up covers the goal");
}

TEST_CASE("A replan tests the vehicle's moves from where it is, and a move into its cell does not close the way out", "[replan]") {
  // Campaign seed 574 (docs/experiments.md#pop-up-campaign): the vehicle stopped at the edge of a
  // pop-up's band, near the edge of its cell, with the pop-up's centre beside its cell's centre.
  // The only way on is the move west, away from the pop-up. Tested from the neighbour's side
  // (centre to the shared edge's midpoint) that move passes within the band; close_edge closes
  // both ways, so the vehicle's exit closed with it and the replan answered no_path.
  Map m(Grid(Layout::hex, 9, 9, 1000.0));
  const Grid& g = m.grid();
  const Cell from{4, 4}, west{4, 3}, goal{4, 0};
  // Walls: every neighbour of the vehicle's cell but west, and the west cell's other exits but west.
  for (int d = 0; d < 6; ++d) {
    const Cell n = *g.neighbor(from, d);
    if (n != west) m.set_obstacle(n);
  }
  for (int d = 0; d < 6; ++d) {
    const Cell n = *g.neighbor(west, d);
    if (n != from && n != Cell{4, 2}) m.set_obstacle(n);
  }
  const CostModel model({}, {});
  const Vec2 c = g.center(from) + Vec2{250.0, -40.0};  // the pop-up's centre, east of the cell's centre
  const double r = 664.0, inflation = 100.0;
  // The vehicle on the band's edge (plus 0.6 m), up and west of the pop-up's centre.
  const Vec2 dir = Vec2{-0.954, 0.30} * (1.0 / std::hypot(0.954, 0.30));
  const Vec2 p = c + dir * (r + inflation + 0.6);
  REQUIRE(g.cell_at(p) == from);
  const Vec2 mid = (g.center(from) + g.center(west)) * 0.5;
  REQUIRE(distance_to_segment(g.center(west), mid, c) < r + inflation);  // the old, neighbour-side test closes it
  const std::vector<Keepout> pop{{c, r}};
  const ReplanAnswer a = replan_around(m, model, p, goal, pop, inflation, exact_planner(), 1);
  INFO(a.plan.message);
  REQUIRE_FALSE(a.plan.cells.empty());
  REQUIRE(a.plan.cells.size() >= 2);
  CHECK(a.plan.cells[1] == west);
  // The first leg flown, vehicle to the first move's cell, is a key node and keeps the vehicle's distance.
  REQUIRE(a.key_nodes.size() >= 2);
  CHECK(a.key_nodes[1] == west);
  CHECK(distance_to_segment(p, g.center(west), c) >= r + inflation - 0.4);
}

TEST_CASE("A replanned path's key nodes include its first move's cell", "[replan]") {
  const Grid g(Layout::hex, 5, 8, 1000.0);
  // Straight east from (2, 1) to (2, 5), then one move NE: key_nodes gives start, turn, goal.
  std::vector<Cell> cells{{2, 1}, {2, 2}, {2, 3}, {2, 4}, {2, 5}, *g.neighbor({2, 5}, 5)};
  const std::vector<Cell> plain = key_nodes(g, cells);
  REQUIRE(plain.size() == 3);
  const std::vector<Cell> keys = replan_key_nodes(g, cells);
  REQUIRE(keys.size() == 4);
  CHECK(keys[0] == Cell{2, 1});
  CHECK(keys[1] == Cell{2, 2});
  CHECK(keys[2] == plain[1]);
  CHECK(keys[3] == plain[2]);
  // A path whose first move already ends at a key node: nothing added.
  const std::vector<Cell> two{{2, 1}, {2, 2}};
  CHECK(replan_key_nodes(g, two) == key_nodes(g, two));
}

namespace {

// Distance from p to a cell's polygon (0 inside).
double distance_to_polygon(const Grid& g, Cell c, Vec2 p) {
  const auto k = g.corners(c);
  double best = 1e18;
  bool inside = true;
  for (int i = 0; i < g.corner_count(); ++i) {
    const Vec2 a = k[i], b = k[(i + 1) % g.corner_count()];
    if ((b - a).cross(p - a) < 0) inside = false;
    best = std::min(best, distance_to_segment(a, b, p));
  }
  return inside ? 0.0 : best;
}

// The least distance from the polyline to any obstacle cell of m, sampled every 5 m.
double terrain_clearance(const Map& m, const std::vector<Vec2>& legs) {
  const Grid& g = m.grid();
  double best = 1e18;
  for (std::size_t i = 0; i + 1 < legs.size(); ++i) {
    const double len = distance(legs[i], legs[i + 1]);
    for (double t = 0; t <= len; t += 5.0) {
      const Vec2 p = legs[i] + (legs[i + 1] - legs[i]) * (t / len);
      for (int j = 0; j < g.cell_count(); ++j) {
        if (!m.is_free(j)) best = std::min(best, distance_to_polygon(g, g.cell(j), p));
      }
    }
  }
  return best;
}

// The least distance from the polyline to a point.
double polyline_distance(const std::vector<Vec2>& legs, Vec2 c) {
  double best = 1e18;
  for (std::size_t i = 0; i + 1 < legs.size(); ++i) best = std::min(best, distance_to_segment(legs[i], legs[i + 1], c));
  return best;
}

}  // namespace

TEST_CASE("A replan leaves a pocket by legs off the cell graph when every move out of the vehicle's cell heads into a band",
          "[replan]") {
  // Campaign seed 579 (docs/experiments.md#pop-up-campaign), shifted ten rows down: the vehicle
  // stopped at the edge of a 1097 m pop-up's band (south-east of it) in a pocket, terrain west,
  // north-west and north; the way on runs south-west between the band and the terrain west, which
  // no straight move to a neighbour's centre does (the south-west one dips into the band), so
  // the cell graph alone answers no_path.
  Map m(Grid(Layout::hex, 9, 9, 1000.0));
  const Grid& g = m.grid();
  const double dy = -10 * 1000.0 * std::sqrt(3.0) / 2.0;
  for (const Cell c : {Cell{4, 0}, Cell{4, 1}, Cell{4, 2}, Cell{5, 0}, Cell{5, 2}, Cell{5, 3}, Cell{3, 0}, Cell{2, 3}, Cell{1, 2},
                       Cell{1, 3}}) {
    m.set_obstacle(c);
  }
  const Cell from{4, 3}, goal{0, 0};
  const Vec2 p{3419.52, 12342.2 + dy};
  REQUIRE(g.cell_at(p) == from);
  const std::vector<Keepout> pops{{{3886.13, 11239.6 + dy}, 1097.31}, {{3841.29, 11385.8 + dy}, 293.053}};
  const double inflation = 100.0;
  const Vec2 c = pops[0].center_m;
  const double keep = std::min(pops[0].radius_m + inflation, distance(p, c) - 1.0);
  // The move south-west, vehicle to the neighbour's centre, dips into the band.
  REQUIRE(distance_to_segment(p, g.center({3, 2}), c) < keep - 100.0);
  const CostModel model({}, {});
  const ReplanAnswer a = replan_around(m, model, p, goal, pops, inflation, exact_planner(), 1);
  INFO(a.plan.message);
  REQUIRE_FALSE(a.plan.cells.empty());
  CHECK(a.pocket_exit);
  CHECK(a.plan.cells.front() == from);
  CHECK(a.plan.cells.back() == goal);
  REQUIRE(a.key_nodes.size() >= 2);
  CHECK(a.key_nodes.front() == from);
  // The legs flown out of the pocket, vehicle (-> via) -> key node 1, keep the vehicle's
  // distance from the pop-up and the safety radius from terrain.
  std::vector<Vec2> legs{p};
  if (a.via_m) legs.push_back(*a.via_m);
  legs.push_back(g.center(a.key_nodes[1]));
  CHECK(polyline_distance(legs, c) >= keep);
  CHECK(polyline_distance(legs, pops[1].center_m) >= pops[1].radius_m + inflation);
  CHECK(terrain_clearance(m, legs) >= inflation - 1.0);
  // And the rest is the cell graph's: every later leg keeps radius + inflation.
  const std::vector<Vec2> rest = path_points(g, std::vector<Cell>(a.key_nodes.begin() + 1, a.key_nodes.end()));
  CHECK(polyline_distance(rest, c) >= pops[0].radius_m + inflation);
  // What the executive is given to fly: the same legs, then the key nodes' centres.
  const std::vector<Vec2> flown = replan_points(g, a);
  REQUIRE(flown.size() == a.key_nodes.size() + (a.via_m ? 1 : 0));
  CHECK(flown[0] == g.center(from));
  for (std::size_t i = 1; i < legs.size(); ++i) CHECK(flown[i] == legs[i]);
  CHECK(flown.back() == g.center(goal));
  // Cells under the legs, each next to the one before.
  for (std::size_t i = 1; i < a.plan.cells.size(); ++i) CHECK(g.direction_between(a.plan.cells[i - 1], a.plan.cells[i]));
}

TEST_CASE("A replan with no way out of the vehicle's pocket still answers no_path", "[replan]") {
  // The same pocket with the gap south-west walled: neither the graph nor legs off it lead on.
  Map m(Grid(Layout::hex, 9, 9, 1000.0));
  const Grid& g = m.grid();
  const double dy = -10 * 1000.0 * std::sqrt(3.0) / 2.0;
  for (const Cell c : {Cell{4, 0}, Cell{4, 1}, Cell{4, 2}, Cell{5, 0}, Cell{5, 2}, Cell{5, 3}, Cell{3, 0}, Cell{3, 1}, Cell{3, 2},
                       Cell{5, 4}, Cell{4, 5}}) {
    m.set_obstacle(c);
  }
  const Vec2 p{3419.52, 12342.2 + dy};
  REQUIRE(g.cell_at(p) == Cell{4, 3});
  const std::vector<Keepout> pops{{{3886.13, 11239.6 + dy}, 1097.31}};
  const ReplanAnswer a = replan_around(m, CostModel({}, {}), p, {0, 0}, pops, 100.0, exact_planner(), 1);
  CHECK(a.plan.cells.empty());
  CHECK_FALSE(a.pocket_exit);
  CHECK(a.plan.message == "the known pop-ups cut every way to the goal");
}
