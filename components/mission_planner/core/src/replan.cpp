#include "hexnav/mission_planner/replan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "hexnav/common/path.hpp"

namespace hexnav::planner {

namespace {

// Distance from p to the convex polygon of a cell (0 inside).
double distance_to_cell(const Grid& g, Cell c, Vec2 p) {
  const auto corners = g.corners(c);
  const int n = g.corner_count();
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const Vec2 a = corners[i];
    const Vec2 b = corners[(i + 1) % n];
    const Vec2 ab = b - a;
    if (ab.cross(p - a) < 0) inside = false;  // corners are counter-clockwise
    const double t = std::clamp((p - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
    best = std::min(best, distance(p, a + ab * t));
  }
  return inside ? 0.0 : best;
}

// Distance from p to the segment [a, b].
double distance_to_segment(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return distance(p, a + ab * t);
}

}  // namespace


std::vector<Cell> cells_covered(const Grid& grid, Vec2 center_m, double radius_m) {
  std::vector<Cell> out;
  for (int i = 0; i < grid.cell_count(); ++i) {
    const Cell c = grid.cell(i);
    if (distance(grid.center(c), center_m) > radius_m + grid.cell_circumradius_m()) continue;
    if (distance_to_cell(grid, c, center_m) < radius_m) out.push_back(c);
  }
  return out;
}

namespace {

double keep_of(Vec2 from_m, const Keepout& k, double inflation_m);

// What one keep-out disk blocks (docs/mission-planner.md#replanning): every move whose flown
// segment, cell centre to cell centre, passes within radius + inflation of its centre, and the
// cells whose centre lies that close (but not the vehicle's own cell). A disk the vehicle is
// already within radius + inflation of (one appeared close, an incursion) keeps only the
// vehicle's distance to its centre: the way out stays open, the way deeper is closed.
void close_blocked(Map& map, Cell from, Vec2 from_m, const Keepout& k, double inflation_m) {
  const Grid& grid = map.grid();
  const double keep = keep_of(from_m, k, inflation_m);
  const double reach = keep + grid.spacing_m() * 1.5;  // an edge within keep has an end within this
  for (int i = 0; i < grid.cell_count(); ++i) {
    const Cell c = grid.cell(i);
    const Vec2 a = grid.center(c);
    if (distance(a, k.center_m) > reach) continue;
    if (c != from && distance(a, k.center_m) < keep) map.set_obstacle(c);
    for (int d = 0; d < grid.direction_count(); ++d) {
      const auto n = grid.neighbor(c, d);
      if (!n) continue;
      const Vec2 b = grid.center(*n);
      // A move out of the vehicle's cell is flown from where the vehicle is (the answer makes
      // its end a key node, replan_key_nodes). Edges close both ways, and one into the
      // vehicle's cell is never flown (a path does not come back to its start): it is decided
      // from the vehicle's side only.
      if (*n == from) continue;
      const Vec2 s0 = c == from ? from_m : a;
      if (distance_to_segment(s0, b, k.center_m) < keep) map.close_edge(c, d);
    }
  }
}

// The keep-out distance a disk asks of a move flown from from_m: radius + inflation, or the
// vehicle's own distance less 1 m when it is already closer (close_blocked).
double keep_of(Vec2 from_m, const Keepout& k, double inflation_m) {
  return std::min(k.radius_m + inflation_m, distance(from_m, k.center_m) - 1.0);
}

// Whether the straight leg [a, b] stays over free cells of `terrain` (sampled every tenth of a
// cell, ends included) and keeps `margin_m` from every obstacle cell's polygon.
bool leg_clear_of_terrain(const Map& terrain, Vec2 a, Vec2 b, double margin_m) {
  const Grid& grid = terrain.grid();
  const double len = distance(a, b);
  const int n = std::max(1, static_cast<int>(std::ceil(len / (grid.spacing_m() * 0.1))));
  for (int i = 0; i <= n; ++i) {
    const auto c = grid.cell_at(a + (b - a) * (static_cast<double>(i) / n));
    if (!c || !terrain.is_free(*c)) return false;
  }
  const double reach = len + grid.cell_circumradius_m() + margin_m;
  for (int i = 0; i < grid.cell_count(); ++i) {
    if (terrain.is_free(i)) continue;
    const Cell c = grid.cell(i);
    const Vec2 o = grid.center(c);
    if (distance(o, a) > reach || distance(o, b) > reach) continue;
    // The leg's closest approach to the cell's polygon: to its edges, since the leg does not
    // enter it (sampled above, and a leg a tenth of a cell from it is caught below).
    const auto corners = grid.corners(c);
    const int m = grid.corner_count();
    for (int j = 0; j < m; ++j) {
      const Vec2 p = corners[j], q = corners[(j + 1) % m];
      // Segment-to-segment distance: the least of the four end-to-segment distances (they do
      // not cross: the leg stays over free cells).
      const double d = std::min({distance_to_segment(a, b, p), distance_to_segment(a, b, q), distance_to_segment(p, q, a),
                                 distance_to_segment(p, q, b)});
      if (d < margin_m) return false;
    }
  }
  return true;
}

// The way out of a pocket (issue 14 item 6, campaign seed 579): when no move out of the
// vehicle's cell leads on (each heads into a band or terrain), the vehicle may still leave at a
// heading no centre-to-centre move has, e.g. along a band's tangent between the band and an
// obstacle, and turn onto the cell graph after. Searched: a straight leg from the vehicle to a
// cell centre two moves away, or two legs, vehicle -> a point `via` (every 5 degrees, 0.4-1 cell
// out) -> a cell centre within two cells of it. Every leg keeps each disk's keep-out distance
// as tested from the vehicle (close_blocked), stays over free cells and keeps inflation_m from
// terrain (the safety radius IDWA keeps from it); the second leg is tested from `via` and from
// where the executive turns onto it (acceptance_radius_m short of `via`, on the first leg). The
// cell reached must lead to the goal on the closed map without coming back through the vehicle's
// cell. Candidates in order of legs' length plus the straight distance on to the goal; the first
// the planner answers is the path.
struct Exit {
  Plan plan;                // from the exit's cell to the goal
  std::optional<Vec2> via;  // the first leg's end, when there are two
};

bool leg_keeps(Vec2 a, Vec2 b, Vec2 from_m, std::span<const Keepout> keepouts, double inflation_m) {
  return std::all_of(keepouts.begin(), keepouts.end(), [&](const Keepout& k) {
    return distance_to_segment(a, b, k.center_m) >= keep_of(from_m, k, inflation_m);
  });
}

std::optional<Exit> exit_from_pocket(const CellGraph& graph, const Map& closed, Cell from, Vec2 from_m, Cell goal,
                                     std::span<const Keepout> keepouts, double inflation_m, double acceptance_radius_m,
                                     const Planner& planner, std::uint64_t seed, const Bounds& bounds) {
  const Map& terrain = graph.map();
  const Grid& grid = terrain.grid();
  const double s = grid.spacing_m();
  Map closed_onward = closed;
  closed_onward.set_obstacle(from);  // the path goes on from the exit's cell, never back through the vehicle's cell
  const CellGraph onward_graph(graph, std::move(closed_onward));
  const Map& onward = onward_graph.map();
  const auto clear = [&](Vec2 a, Vec2 b) {
    return leg_keeps(a, b, from_m, keepouts, inflation_m) && leg_clear_of_terrain(terrain, a, b, inflation_m);
  };
  std::vector<char> leads(static_cast<std::size_t>(grid.cell_count()), -1);  // memo: the cell reaches the goal
  const auto usable = [&](Cell c) {
    if (c == from || !onward.is_free(c)) return false;
    char& m = leads[static_cast<std::size_t>(grid.index(c))];
    if (m < 0) m = onward.reachable(c, goal) ? 1 : 0;
    return m == 1;
  };
  struct Candidate {
    double score;
    Cell cell;
    std::optional<Vec2> via;
  };
  std::vector<Candidate> candidates;
  const Vec2 goal_m = grid.center(goal);
  const auto near = [&](Vec2 p, double r) {
    std::vector<Cell> out;
    for (int i = 0; i < grid.cell_count(); ++i) {
      const Cell c = grid.cell(i);
      if (distance(grid.center(c), p) <= r) out.push_back(c);
    }
    return out;
  };
  // One leg: to a cell centre two moves away (one move away is what close_blocked tested).
  for (const Cell c : near(from_m, 2.2 * s)) {
    if (distance(grid.center(c), from_m) < 1.2 * s || !usable(c)) continue;
    if (clear(from_m, grid.center(c))) {
      candidates.push_back({distance(from_m, grid.center(c)) + distance(grid.center(c), goal_m), c, std::nullopt});
    }
  }
  // Two legs, through a point off the graph.
  const std::vector<Cell> around = near(from_m, 3.5 * s);
  for (int deg = 0; deg < 360; deg += 5) {
    const double th = deg * 3.14159265358979323846 / 180.0;
    const Vec2 u{std::cos(th), std::sin(th)};
    for (const double t : {0.4, 0.6, 0.8, 1.0}) {
      const double len1 = t * s;
      if (len1 <= acceptance_radius_m) continue;
      const Vec2 via = from_m + u * len1;
      if (!clear(from_m, via)) continue;
      const Vec2 turn = from_m + u * (len1 - acceptance_radius_m);
      for (const Cell c : around) {
        const Vec2 b = grid.center(c);
        if (distance(b, via) > 2.0 * s || distance(b, via) <= acceptance_radius_m || !usable(c)) continue;
        if (!clear(via, b) || !clear(turn, b)) continue;
        candidates.push_back({len1 + distance(via, b) + distance(b, goal_m), c, via});
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) { return x.score < y.score; });
  Cell tried{-1, -1};
  for (const Candidate& c : candidates) {
    if (c.cell == tried) continue;
    tried = c.cell;
    Plan p = planner(onward_graph.problem(c.cell, goal), bounds, seed);
    if (p.cells.empty()) continue;
    return Exit{std::move(p), c.via};
  }
  return std::nullopt;
}

}  // namespace

ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal, std::span<const Keepout> keepouts,
                           double inflation_m, const Planner& planner, std::uint64_t seed, double acceptance_radius_m,
                           const Bounds& bounds) {
  const CellGraph graph(map, model);
  return replan_around(graph, from_m, goal, keepouts, inflation_m, planner, seed, acceptance_radius_m, bounds);
}

ReplanAnswer replan_around(const CellGraph& graph, Vec2 from_m, Cell goal, std::span<const Keepout> keepouts,
                           double inflation_m, const Planner& planner, std::uint64_t seed, double acceptance_radius_m,
                           const Bounds& bounds) {
  ReplanAnswer a;
  const Map& map = graph.map();
  const Grid& grid = map.grid();
  const auto from = grid.cell_at(from_m);
  if (!from || !map.is_free(*from)) {
    a.plan.message = "the vehicle is not over a free cell";
    return a;
  }
  a.from = *from;
  Map closed = map;
  for (const Keepout& k : keepouts) close_blocked(closed, *from, from_m, k, inflation_m);
  if (!closed.is_free(goal)) {
    a.plan.message = "a pop-up covers the goal";
  } else if (closed.reachable(*from, goal)) {
    const CellGraph closed_graph(graph, std::move(closed));
    a.plan = planner(closed_graph.problem(*from, goal), bounds, seed);
    a.key_nodes = replan_key_nodes(grid, a.plan.cells);
  } else if (auto exit = exit_from_pocket(graph, closed, *from, from_m, goal, keepouts, inflation_m, acceptance_radius_m,
                                          planner, seed, bounds)) {
    // Flown: vehicle (-> via) -> the exit cell's centre -> the plan on from there. The cells
    // are those under the legs, then the plan's.
    const std::vector<Cell> onward_cells = std::move(exit->plan.cells);
    a.plan = std::move(exit->plan);
    a.plan.cells.clear();
    const Vec2 exit_m = grid.center(onward_cells.front());
    std::vector<Vec2> legs{from_m};
    if (exit->via) legs.push_back(*exit->via);
    legs.push_back(exit_m);
    a.plan.cells.push_back(*from);
    for (std::size_t i = 0; i + 1 < legs.size(); ++i) {
      const int n = std::max(1, static_cast<int>(std::ceil(distance(legs[i], legs[i + 1]) / (grid.spacing_m() * 0.1))));
      for (int j = 1; j <= n; ++j) {
        const auto c = grid.cell_at(legs[i] + (legs[i + 1] - legs[i]) * (static_cast<double>(j) / n));
        if (c && *c != a.plan.cells.back() && *c != onward_cells.front()) a.plan.cells.push_back(*c);
      }
    }
    a.plan.cells.insert(a.plan.cells.end(), onward_cells.begin(), onward_cells.end());
    a.key_nodes = {*from};
    const std::vector<Cell> onward_keys = key_nodes(grid, onward_cells);
    a.key_nodes.insert(a.key_nodes.end(), onward_keys.begin(), onward_keys.end());
    a.via_m = exit->via;
    a.pocket_exit = true;
  } else {
    a.plan.message = "the known pop-ups cut every way to the goal";
  }
  return a;
}

std::vector<Cell> replan_key_nodes(const Grid& grid, std::span<const Cell> cells) {
  std::vector<Cell> keys = key_nodes(grid, cells);
  if (cells.size() > 2 && keys.size() > 1 && keys[1] != cells[1]) keys.insert(keys.begin() + 1, cells[1]);
  return keys;
}

std::vector<Vec2> replan_points(const Grid& grid, const ReplanAnswer& answer) {
  std::vector<Vec2> points = path_points(grid, answer.key_nodes);
  if (answer.via_m && !points.empty()) points.insert(points.begin() + 1, *answer.via_m);
  return points;
}

}  // namespace hexnav::planner
