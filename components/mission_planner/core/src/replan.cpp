#include "hexnav/mission_planner/replan.hpp"

#include <algorithm>
#include <limits>

#include "hexnav/common/path.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"

namespace hexnav::planner {

namespace {

PlanAnswer answer_of(const Plan& plan) {
  PlanAnswer a;
  // A cancelled or timed-out run may hold the best path so far: not an answer.
  const bool answered = plan.status == Status::ok && !plan.cells.empty();
  if (answered) a.cells = plan.cells;
  a.message = answered ? "" : std::string(to_string(plan.status)) + (plan.message.empty() ? "" : ": " + plan.message);
  a.runtime_ms = plan.runtime_ms;
  return a;
}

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

// The two colonies differ only in their type (and its default config).
template <class Colony>
PlanFunction colony_planner(const std::atomic<bool>* cancel) {
  return [cancel](const Map& map, const CostModel& model, Cell start, Cell goal, std::uint64_t seed) {
    const EdgeCosts costs(map, model);
    const Colony colony;
    Bounds bounds;
    bounds.cancel = cancel;
    return answer_of(colony.plan({&map, &costs, start, goal}, bounds, seed));
  };
}

PlanFunction icaco_planner(const std::atomic<bool>* cancel) { return colony_planner<Icaco>(cancel); }

PlanFunction icaco_planner(const IcacoConfig& config, const std::atomic<bool>* cancel) {
  return [config, cancel](const Map& map, const CostModel& model, Cell start, Cell goal, std::uint64_t seed) {
    const EdgeCosts costs(map, model);
    const Icaco colony(config);
    Bounds bounds;
    bounds.cancel = cancel;
    return answer_of(colony.plan({&map, &costs, start, goal}, bounds, seed));
  };
}

PlanFunction caco_planner(const std::atomic<bool>* cancel) { return colony_planner<Caco>(cancel); }

PlanFunction exact_planner(const std::atomic<bool>* cancel) {
  return [cancel](const Map& map, const CostModel& model, Cell start, Cell goal, std::uint64_t) {
    const EdgeCosts costs(map, model);
    Bounds bounds;
    bounds.cancel = cancel;
    return answer_of(plan_exact({&map, &costs, start, goal}, bounds));
  };
}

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

// What one keep-out disk blocks (docs/mission-planner.md#replanning): every move whose flown
// segment, cell centre to cell centre, passes within radius + inflation of its centre, and the
// cells whose centre lies that close (but not the vehicle's own cell). A disk the vehicle is
// already within radius + inflation of (one appeared close, an incursion) keeps only the
// vehicle's distance to its centre: the way out stays open, the way deeper is closed.
void close_blocked(Map& map, Cell from, Vec2 from_m, const Keepout& k, double inflation_m) {
  const Grid& grid = map.grid();
  const double keep = std::min(k.radius_m + inflation_m, distance(from_m, k.center_m) - 1.0);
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

}  // namespace

ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal, std::span<const Keepout> keepouts,
                           double inflation_m, const PlanFunction& planner, std::uint64_t seed) {
  ReplanAnswer a;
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
  } else if (!closed.reachable(*from, goal)) {
    a.plan.message = "the known pop-ups cut every way to the goal";
  } else {
    a.plan = planner(closed, model, *from, goal, seed);
    a.key_nodes = replan_key_nodes(grid, a.plan.cells);
  }
  return a;
}

std::vector<Cell> replan_key_nodes(const Grid& grid, std::span<const Cell> cells) {
  std::vector<Cell> keys = key_nodes(grid, cells);
  if (cells.size() > 2 && keys.size() > 1 && keys[1] != cells[1]) keys.insert(keys.begin() + 1, cells[1]);
  return keys;
}

}  // namespace hexnav::planner
