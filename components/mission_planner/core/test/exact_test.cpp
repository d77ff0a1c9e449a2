#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "hexnav/common/path.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "test_worlds.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;

namespace {

// The cheapest simple path by enumerating all of them (tiny maps only).
struct BruteForce {
  const World& w;
  std::vector<std::uint8_t> on_path;
  double best = std::numeric_limits<double>::infinity();

  explicit BruteForce(const World& world)
      : w(world), on_path(static_cast<std::size_t>(world.map.grid().cell_count()), 0) {}

  void dfs(Cell c, double cost) {
    if (cost >= best) return;  // F only grows along a path
    if (c == w.goal) {
      best = cost;
      return;
    }
    const Grid& g = w.map.grid();
    for (int d = 0; d < g.direction_count(); ++d) {
      const auto n = w.map.step(c, d);
      if (!n || on_path[static_cast<std::size_t>(g.index(*n))]) continue;
      on_path[static_cast<std::size_t>(g.index(*n))] = 1;
      dfs(*n, cost + w.model.segment(g.center(c), g.center(*n)).cost);
      on_path[static_cast<std::size_t>(g.index(*n))] = 0;
    }
  }

  double solve() {
    on_path[static_cast<std::size_t>(w.map.grid().index(w.start))] = 1;
    dfs(w.start, 0.0);
    return best;
  }
};

// The fewest turns among all simple paths of optimal F (within kCostTieTolerance), by
// enumerating them: an independent check of plan_exact's fewest-turn search (its own F from the
// cost model's segments, its own turn count, no Dijkstra).
struct FewestTurnsBruteForce {
  const World& w;
  double limit;
  std::vector<std::uint8_t> on_path;
  int best = std::numeric_limits<int>::max();

  FewestTurnsBruteForce(const World& world, double optimum)
      : w(world),
        limit(optimum * (1 + kCostTieTolerance)),
        on_path(static_cast<std::size_t>(world.map.grid().cell_count()), 0) {}

  void dfs(Cell c, int prev_dir, double cost, int turns) {
    if (cost > limit || turns >= best) return;  // F and turns only grow along a path
    if (c == w.goal) {
      best = turns;
      return;
    }
    const Grid& g = w.map.grid();
    for (int d = 0; d < g.direction_count(); ++d) {
      const auto n = w.map.step(c, d);
      if (!n || on_path[static_cast<std::size_t>(g.index(*n))]) continue;
      on_path[static_cast<std::size_t>(g.index(*n))] = 1;
      dfs(*n, d, cost + w.model.segment(g.center(c), g.center(*n)).cost, turns + (prev_dir >= 0 && d != prev_dir ? 1 : 0));
      on_path[static_cast<std::size_t>(g.index(*n))] = 0;
    }
  }

  int solve() {
    on_path[static_cast<std::size_t>(w.map.grid().index(w.start))] = 1;
    dfs(w.start, -1, 0.0, 0);
    return best;
  }
};

}  // namespace

TEST_CASE("plan_exact: among optimal paths the fewest turns, as exhaustive enumeration finds", "[exact]") {
  struct Size {
    Layout layout;
    int rows;
    int cols;
    int threats;
  };
  // Few threats: open maps have many paths of equal F, and they differ in turns.
  const Size sizes[] = {{Layout::hex, 5, 5, 0}, {Layout::hex, 5, 6, 1}, {Layout::hex, 6, 5, 0}, {Layout::hex, 4, 7, 1},
                        {Layout::square8, 5, 5, 0}, {Layout::square8, 4, 6, 1}};
  int compared = 0;
  int tied = 0;  // maps where the plain Dijkstra's path has more turns than the fewest
  for (const Size& s : sizes) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      auto w = random_world(s.layout, s.rows, s.cols, seed, 0.15, s.threats, 1000.0);
      const Plan plan = plan_exact(w->problem());
      INFO(to_string(s.layout) << " " << s.rows << "x" << s.cols << " seed " << seed);
      if (plan.status == Status::no_path) continue;
      REQUIRE(plan.status == Status::ok);
      REQUIRE(validate_path(w->map, plan.cells, w->start, w->goal).ok());
      const double optimum = BruteForce(*w).solve();
      CHECK(plan.cost == Approx(optimum).epsilon(1e-12));
      REQUIRE(plan.optimum_cost);
      CHECK(*plan.optimum_cost == Approx(optimum).epsilon(1e-12));
      const int fewest = FewestTurnsBruteForce(*w, optimum).solve();
      REQUIRE(plan.optimum_turns);
      CHECK(*plan.optimum_turns == fewest);
      CHECK(count_turns(w->map.grid(), plan.cells) == fewest);
      CHECK(path_metrics(w->map, w->model, plan.cells).turns == fewest);
      CHECK(plan.optimum_cells == plan.cells);
      const Plan plain = plan_exact(w->problem(), {}, ExactObjective::cost_only);
      CHECK(plain.cost == Approx(optimum).epsilon(1e-12));
      CHECK_FALSE(plain.optimum_turns);
      if (count_turns(w->map.grid(), plain.cells) > fewest) ++tied;
      ++compared;
    }
  }
  CHECK(compared > 50);
  CHECK(tied > 5);  // the check has teeth: the plain Dijkstra's tie-break often turns more
}

TEST_CASE("plan_exact equals brute-force enumeration of simple paths on small maps", "[exact]") {
  struct Size {
    Layout layout;
    int rows;
    int cols;
  };
  const Size sizes[] = {{Layout::hex, 4, 4}, {Layout::hex, 3, 5}, {Layout::hex, 5, 3},
                        {Layout::square8, 4, 4}, {Layout::square8, 3, 5}};
  int compared = 0;
  int unreachable = 0;
  for (const Size& s : sizes) {
    for (std::uint64_t seed = 1; seed <= 25; ++seed) {
      auto w = random_world(s.layout, s.rows, s.cols, seed, 0.2, 2, 1000.0);
      const double expected = BruteForce(*w).solve();
      const Plan plan = plan_exact(w->problem());
      INFO(to_string(s.layout) << " " << s.rows << "x" << s.cols << " seed " << seed);
      if (expected == std::numeric_limits<double>::infinity()) {
        CHECK(plan.status == Status::no_path);
        CHECK(plan.cells.empty());
        ++unreachable;
        continue;
      }
      REQUIRE(plan.status == Status::ok);
      CHECK(plan.cost == Approx(expected).epsilon(1e-12));
      REQUIRE(validate_path(w->map, plan.cells, w->start, w->goal).ok());
      CHECK(path_metrics(w->map, w->model, plan.cells).cost.cost == Approx(plan.cost).epsilon(1e-12));
      ++compared;
    }
  }
  CHECK(compared > 80);  // the obstacle density leaves most maps connected
  CHECK(unreachable > 0);  // and the no-path branch is exercised too
}

TEST_CASE("plan_exact on a larger map: valid path, cost through cell centres, no detour", "[exact]") {
  auto w = blob_world(Layout::hex, 40, 40, 7, 10, 5);
  const Plan plan = plan_exact(w->problem());
  REQUIRE(plan.status == Status::ok);
  REQUIRE(validate_path(w->map, plan.cells, w->start, w->goal).ok());
  CHECK(path_metrics(w->map, w->model, plan.cells).cost.cost == Approx(plan.cost).epsilon(1e-9));
  CHECK(plan.best_iteration == 0);
  CHECK(plan.convergence.empty());
  // Open map without threats: cost is the hex distance in km.
  auto open = random_world(Layout::hex, 10, 10, 1, 0.0, 0);
  const Plan straight = plan_exact(open->problem());
  REQUIRE(straight.status == Status::ok);
  CHECK(straight.cells.size() == 15);  // hex distance (0,0) -> (9,9) is 14 moves
  CHECK(straight.cost == Approx(14.0));
}

TEST_CASE("plan_exact: start equals goal, unreachable goal, invalid requests", "[exact]") {
  auto w = random_world(Layout::hex, 6, 6, 3, 0.0, 1);
  Problem p = w->problem();
  p.goal = p.start;
  Plan same = plan_exact(p);
  CHECK(same.status == Status::ok);
  CHECK(same.cells == std::vector<Cell>{p.start});
  CHECK(same.cost == 0.0);

  // Wall off the goal.
  Map walled = w->map;
  for (int c = 0; c < 6; ++c) walled.set_obstacle({3, c});
  const EdgeCosts walled_costs(walled, w->model);
  const Plan none = plan_exact(Problem{&walled, &walled_costs, {0, 0}, {5, 5}});
  CHECK(none.status == Status::no_path);
  CHECK_FALSE(none.message.empty());
  CHECK(none.cost == std::numeric_limits<double>::infinity());

  Problem bad = w->problem();
  bad.map = nullptr;
  Plan r = plan_exact(bad);
  CHECK(r.status == Status::invalid_request);
  CHECK_THAT(r.message, Catch::Contains("map"));

  bad = w->problem();
  bad.costs = nullptr;
  CHECK_THAT(plan_exact(bad).message, Catch::Contains("costs"));

  bad = w->problem();
  bad.goal = {6, 0};
  r = plan_exact(bad);
  CHECK(r.status == Status::invalid_request);
  CHECK_THAT(r.message, Catch::Contains("goal") && Catch::Contains("off the grid"));

  bad = w->problem();
  bad.map = &walled;
  bad.start = {3, 2};
  r = plan_exact(bad);
  CHECK(r.status == Status::invalid_request);
  CHECK_THAT(r.message, Catch::Contains("start") && Catch::Contains("obstacle"));

  // Costs of another grid.
  auto other = random_world(Layout::hex, 7, 6, 3, 0.0, 0);
  bad = w->problem();
  bad.costs = &other->costs;
  r = plan_exact(bad);
  CHECK(r.status == Status::invalid_request);
  CHECK_THAT(r.message, Catch::Contains("cells"));
  auto square = random_world(Layout::square8, 6, 6, 3, 0.0, 0);
  bad.costs = &square->costs;
  CHECK_THAT(plan_exact(bad).message, Catch::Contains("directions"));
}

TEST_CASE("plan_exact honours cancel and deadline", "[exact]") {
  auto w = random_world(Layout::hex, 300, 300, 5, 0.1, 0);
  std::atomic<bool> cancel{true};
  Bounds b;
  b.cancel = &cancel;
  const Plan c = plan_exact(w->problem(), b);
  CHECK(c.status == Status::cancelled);
  CHECK(c.cells.empty());
  // Seen before any search work (how fast that is: hexnav_bench_planner's BM_StopBeforeStart).
  CHECK(c.message == "cancelled before the search started");

  Bounds late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const Plan l = plan_exact(w->problem(), late);
  CHECK(l.status == Status::deadline_exceeded);
  CHECK(l.message == "deadline passed before the search started");
  CHECK(l.cells.empty());

  // A deadline that passes during the search is seen at a poll, not only at the start: set a
  // tenth of the way into the search (timed here, unbounded). A descheduled test thread can make
  // an attempt see it at the start instead; one of ten must stop during the search.
  const Plan full = plan_exact(w->problem());
  REQUIRE(full.status == Status::ok);
  const auto tenth = std::chrono::duration<double, std::milli>(full.runtime_ms / 10.0);
  int during = 0;
  for (int attempt = 0; attempt < 10 && during == 0; ++attempt) {
    Bounds soon;
    soon.deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(tenth);
    const Plan s = plan_exact(w->problem(), soon);
    INFO("attempt " << attempt << ": " << to_string(s.status) << ", " << s.message);
    if (s.status == Status::ok) continue;  // this run outpaced the timed one
    CHECK(s.status == Status::deadline_exceeded);
    CHECK(s.cells.empty());
    if (s.message == "deadline passed during the search") ++during;
  }
  CHECK(during == 1);
}

TEST_CASE("Status names", "[exact]") {
  CHECK(to_string(Status::ok) == "ok");
  CHECK(to_string(Status::no_path) == "no_path");
  CHECK(to_string(Status::cancelled) == "cancelled");
  CHECK(to_string(Status::deadline_exceeded) == "deadline_exceeded");
  CHECK(to_string(Status::invalid_request) == "invalid_request");
}
