#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "hexnav/common/path.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "plan_checks.hpp"
#include "test_worlds.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;

namespace {

bool same_plan(const Plan& a, const Plan& b) {
  return a.status == b.status && a.cells == b.cells && a.cost == b.cost && a.convergence == b.convergence &&
         a.iteration_best == b.iteration_best && a.best_iteration == b.best_iteration && a.walks == b.walks &&
         a.failed_walks == b.failed_walks;
}

IcacoConfig two_threads(IcacoConfig c) {
  c.threads = 2;
  c.parallel_min_work = 0;  // use both threads even on small maps
  return c;
}

}  // namespace

TEST_CASE("IcacoConfig presets and validation", "[icaco]") {
  const IcacoConfig p = IcacoConfig::paper();
  CHECK(p.alpha == 1.5);
  CHECK(p.beta == 7.0);
  CHECK(p.rho == 0.3);
  CHECK(p.q == 1.0);
  CHECK(p.turn_cost == 0.5);
  CHECK(p.turn_angle_cost_per_rad == 0.5);
  CHECK(p.centre_line_sigma_spacings == 1.0);
  CHECK(p.iterations == 100);
  CHECK(p.ants == 0);  // free cells / 6
  CHECK_FALSE(p.mmas_bounds);
  CHECK(p.restart_after_stagnant_iterations == 0);
  CHECK(p.local_search_depth == 0);
  CHECK(p.centre_line_sigma_per_distance == 0.0);
  CHECK(p.threads == 1);
  CHECK_FALSE(p.wall_distance);
  CHECK(p.goal_pull_distance == 0.0);
  CHECK_FALSE(p.prefer_fewer_turns);
  CHECK(p.max_ants == 0);  // no limit
  CHECK(IcacoConfig::defaults().wall_distance);
  CHECK(IcacoConfig::defaults().local_search_span <= 10);
  CHECK(IcacoConfig::defaults().max_ants == 30);
  CHECK(p.stop_after_stagnant_iterations == 0);  // the paper runs every iteration
  CHECK(IcacoConfig::defaults().stop_after_stagnant_iterations == 30);
  CHECK(p.validate().ok());
  CHECK(IcacoConfig::defaults().validate().ok());

  IcacoConfig c;
  c.rho = 0.0;
  REQUIRE_FALSE(c.validate().ok());
  CHECK_THAT(error_text(c.validate()), Catch::StartsWith("rho"));
  c = IcacoConfig{};
  c.beta = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(error_text(c.validate()), Catch::StartsWith("beta"));
  c = IcacoConfig{};
  c.ants = -1;
  CHECK_THAT(error_text(c.validate()), Catch::StartsWith("ants"));
  c = IcacoConfig{};
  c.threads = 0;
  CHECK_THAT(error_text(c.validate()), Catch::StartsWith("threads"));
  c = IcacoConfig{};
  c.mmas_min_ratio = 1.5;
  CHECK_THAT(error_text(c.validate()), Catch::StartsWith("mmas_min_ratio"));
  c = IcacoConfig{};
  c.local_search_depth = 9;
  CHECK_THAT(error_text(c.validate()), Catch::StartsWith("local_search_depth"));

  auto w = random_world(Layout::hex, 8, 8, 1, 0.1, 1);
  c = IcacoConfig{};
  c.centre_line_sigma_spacings = -1.0;
  const Plan bad = Icaco(c).plan(w->problem(), {}, 1);
  CHECK(bad.status == Status::invalid_request);
  CHECK_THAT(bad.message, Catch::Contains("centre_line_sigma_spacings"));
}

TEST_CASE("ICACO returns valid paths whose cost is F through the cell centres", "[icaco]") {
  for (const IcacoConfig& config : {IcacoConfig::paper(), IcacoConfig::defaults()}) {
    int planned = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      auto w = seed % 2 ? blob_world(Layout::hex, 16, 16, seed, 4, 3) : random_world(Layout::hex, 12, 14, seed, 0.25, 3);
      if (!w->map.reachable(w->start, w->goal)) continue;
      ++planned;
      const Plan plan = Icaco(config).plan(w->problem(), {}, seed);
      INFO("seed " << seed << " mmas " << config.mmas_bounds);
      check_plan_is_honest(*w, plan);
      CHECK(plan.cost >= plan_exact(w->problem()).cost * (1 - 1e-12));
      const int ants = std::max(1, w->map.free_count() / 6);
      CHECK(plan.walks == static_cast<std::int64_t>(plan.iterations) * (config.max_ants > 0 ? std::min(ants, config.max_ants) : ants));
      // The paper runs every iteration; the default ends once its best has stood for
      // stop_after_stagnant_iterations (converged), never before.
      if (config.stop_after_stagnant_iterations == 0) {
        CHECK(plan.iterations == config.iterations);
        CHECK_FALSE(plan.converged);
      } else if (plan.converged) {
        CHECK(plan.iterations - plan.best_iteration == config.stop_after_stagnant_iterations);
        CHECK(plan.iterations < config.iterations);
      } else {
        CHECK(plan.iterations == config.iterations);
      }
    }
    CHECK(planned >= 3);  // the worlds skipped as unreachable must not leave nothing checked
  }
}

TEST_CASE("ICACO also plans on square8 grids", "[icaco]") {
  auto w = blob_world(Layout::square8, 16, 16, 3, 4, 2);
  REQUIRE(w->map.reachable(w->start, w->goal));
  check_plan_is_honest(*w, Icaco().plan(w->problem(), {}, 5));
}

TEST_CASE("ICACO: same seed, same result, with one thread or two", "[icaco]") {
  auto w = blob_world(Layout::hex, 20, 20, 11, 5, 3);
  for (const IcacoConfig& base : {IcacoConfig::paper(), IcacoConfig::defaults()}) {
    IcacoConfig one = base;
    one.threads = 1;
    const Plan a = Icaco(one).plan(w->problem(), {}, 42);
    const Plan b = Icaco(two_threads(base)).plan(w->problem(), {}, 42);
    const Plan c = Icaco(two_threads(base)).plan(w->problem(), {}, 42);
    CHECK(same_plan(a, b));
    CHECK(same_plan(b, c));
    // The seed matters.
    const Plan other = Icaco(one).plan(w->problem(), {}, 43);
    CHECK(other.iteration_best != a.iteration_best);
  }
}

TEST_CASE("ICACO honours the bounds", "[icaco]") {
  auto w = blob_world(Layout::hex, 30, 30, 2, 8, 4);
  const Icaco icaco(two_threads(IcacoConfig{}));

  Bounds few;
  few.max_iterations = 7;
  int calls = 0;
  const Plan p = icaco.plan(w->problem(), few, 1, [&](const Progress& pr) {
    ++calls;
    CHECK(pr.iteration == calls);
    CHECK(pr.max_iterations == 7);
  });
  CHECK(p.iterations == 7);
  CHECK(calls == 7);
  check_plan_is_honest(*w, p);

  std::atomic<bool> cancel{true};
  Bounds cancelled;
  cancelled.cancel = &cancel;
  const Plan c = icaco.plan(w->problem(), cancelled, 1);
  CHECK(c.status == Status::cancelled);
  // Stopped before the first iteration: no ant walked (how fast: BM_StopBeforeStart).
  CHECK(c.iterations == 0);
  CHECK(c.walks == 0);
  CHECK(c.convergence.empty());
  CHECK(c.message == "cancelled after 0 iterations");
  CHECK(c.cells.empty());

  // Cancelled from the progress callback after iteration 3: the best so far comes back.
  std::atomic<bool> stop{false};
  Bounds mid;
  mid.cancel = &stop;
  const Plan m = icaco.plan(w->problem(), mid, 1, [&](const Progress& pr) {
    if (pr.iteration == 3) stop = true;
  });
  CHECK(m.status == Status::cancelled);
  CHECK(m.iterations == 3);
  REQUIRE_FALSE(m.cells.empty());
  CHECK(validate_path(w->map, m.cells, w->start, w->goal).ok());

  Bounds late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::milliseconds(1);
  const Plan d = icaco.plan(w->problem(), late, 1);
  CHECK(d.status == Status::deadline_exceeded);
  CHECK(d.iterations == 0);
  CHECK_FALSE(d.message.empty());

  Bounds zero;
  zero.max_iterations = 0;
  CHECK(icaco.plan(w->problem(), zero, 1).status == Status::invalid_request);
}

TEST_CASE("ICACO: unreachable goal, trivial and invalid requests", "[icaco]") {
  auto w = random_world(Layout::hex, 10, 10, 4, 0.0, 1);
  Map walled = w->map;
  for (int c = 0; c < 10; ++c) walled.set_obstacle({5, c});
  const EdgeCosts costs(walled, w->model);
  const Plan none = Icaco().plan(Problem{&walled, &costs, {0, 0}, {9, 9}}, {}, 1);
  CHECK(none.status == Status::no_path);
  CHECK(none.cells.empty());
  CHECK_FALSE(none.message.empty());

  Problem same = w->problem();
  same.goal = same.start;
  const Plan trivial = Icaco().plan(same, {}, 1);
  CHECK(trivial.status == Status::ok);
  CHECK(trivial.cells.size() == 1);

  Problem bad = w->problem();
  bad.start = {-1, 0};
  const Plan r = Icaco().plan(bad, {}, 1);
  CHECK(r.status == Status::invalid_request);
  CHECK_THAT(r.message, Catch::Contains("start"));
}

TEST_CASE("ICACO dead ends: ants backtrack out of a closed pocket", "[icaco]") {
  // A corridor with side pockets: greedy ants enter them and must back out.
  Map map(Grid(Layout::hex, 9, 12, 1000.0));
  for (int c = 0; c < 12; ++c) {
    if (c != 11) map.set_obstacle({4, c});
  }
  for (int r = 1; r < 4; ++r) map.set_obstacle({r, 9});
  auto w = std::make_unique<World>(map, std::vector<ThreatZone>{}, CostWeights{}, Cell{0, 0}, Cell{8, 0});
  REQUIRE(w->map.reachable(w->start, w->goal));
  IcacoConfig c = IcacoConfig::paper();
  c.iterations = 5;
  const Plan p = Icaco(c).plan(w->problem(), {}, 3);
  check_plan_is_honest(*w, p);
}

// A serpentine corridor: the only path is ~10x longer than the open-grid distance, far beyond
// the default walk cap, which must grow until ants get through.
TEST_CASE("ICACO's walk cap grows until ants reach a far goal", "[icaco]") {
  Map map(Grid(Layout::hex, 13, 13, 1000.0));
  for (int wall = 1; wall < 13; wall += 2) {
    const int gap = (wall / 2) % 2 == 0 ? 12 : 0;  // alternate the opening right and left
    for (int c = 0; c < 13; ++c) {
      if (c != gap) map.set_obstacle({wall, c});
    }
  }
  const CostModel model({}, {});
  const EdgeCosts costs(map, model);
  const Problem problem{&map, &costs, Cell{0, 0}, Cell{12, 0}};
  REQUIRE(map.reachable(problem.start, problem.goal));
  const Plan exact = plan_exact(problem);
  REQUIRE(exact.status == Status::ok);
  REQUIRE(exact.cells.size() > 60);  // vs 12 moves on an open grid: the default cap is 30
  IcacoConfig c = IcacoConfig::defaults();
  c.iterations = 20;
  const Plan p = Icaco(c).plan(problem, {}, 1);
  REQUIRE(p.status == Status::ok);
  CHECK(validate_path(map, p.cells, problem.start, problem.goal).ok());
  CHECK(p.cost == Approx(exact.cost));
}

// The requirement on every 20x20 and 30x30 scenario of the library (whatever files it holds):
// the default preset finds the exact optimum in at least 29 of seeds 1..30. The paper
// preset's rate is printed, not asserted (docs/mission-planner.md).
TEST_CASE("ICACO default preset finds the exact optimum on the library scenarios", "[icaco][library]") {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(scenario_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    auto loaded = load_scenario(entry.path());
    REQUIRE(loaded.ok());
    const Grid& g = loaded->map.grid();
    if ((g.rows() == 20 && g.cols() == 20) || (g.rows() == 30 && g.cols() == 30)) names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  REQUIRE(names.size() >= 4);  // u-trap-20 (hex and square8), terrain-20, terrain-30
  for (const std::string& name : names) {
    auto w = scenario_world(name);
    REQUIRE(w);
    const Plan exact = plan_exact(w->problem());
    REQUIRE(exact.status == Status::ok);
    int hits_default = 0;
    int hits_paper = 0;
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
      const Plan d = Icaco(IcacoConfig::defaults()).plan(w->problem(), {}, seed);
      REQUIRE(d.status == Status::ok);
      REQUIRE(validate_path(w->map, d.cells, w->start, w->goal).ok());
      if (std::abs(d.cost - exact.cost) <= 1e-9 * exact.cost) ++hits_default;
      const Plan p = Icaco(IcacoConfig::paper()).plan(w->problem(), {}, seed);
      if (p.status == Status::ok && std::abs(p.cost - exact.cost) <= 1e-9 * exact.cost) ++hits_paper;
    }
    std::printf("%s: optimum %.4f, default preset %d/30, paper preset %d/30\n", name.c_str(), exact.cost, hits_default, hits_paper);
    INFO(name << ": default " << hits_default << "/30, paper " << hits_paper << "/30");
    CHECK(hits_default >= 29);
  }
}

TEST_CASE("ICACO learns its way where its distance heuristic misleads it", "[icaco]") {
  // A corridor map: a wall across the middle with two gaps. The short gap, on the start-goal
  // line, lies in an expensive threat zone; the other gap is a longer, cheap way round. The ants'
  // heuristic (eq. 9's d_jE around the walls, lengths only) points at the short gap; only the
  // pheromone (F of the paths found) can teach them the other.
  Map map(Grid(Layout::hex, 14, 22, 1000.0));
  const int wall = 11;
  for (int r = 0; r < 14; ++r) {
    if (r == 7 || r == 1) continue;  // the gaps: row 7 (short, threatened) and row 1 (long, cheap)
    map.set_obstacle({r, wall});
  }
  const Grid& g = map.grid();
  std::vector<ThreatZone> zones{zone("radar", g.center({7, wall}), 3500.0, 6.0)};
  World w(std::move(map), std::move(zones), CostWeights{}, Cell{7, 1}, Cell{7, 20});
  const Plan exact = plan_exact(w.problem());
  REQUIRE(exact.status == Status::ok);
  // The heuristic misleads: the shortest way by length (threat ignored) is far from optimal in F.
  CostModel lengths_only(std::vector<ThreatZone>{}, CostWeights{});
  const EdgeCosts length_costs(w.map, lengths_only);
  const Plan shortest = plan_exact({&w.map, &length_costs, w.start, w.goal});
  REQUIRE(shortest.status == Status::ok);
  const double shortest_f = path_metrics(w.map, w.model, shortest.cells).cost.cost;
  REQUIRE(shortest_f > 1.3 * exact.cost);
  // Through the short gap or round by the long one: the optimum goes round.
  const auto through = [&](const std::vector<Cell>& cells, Cell c) { return std::find(cells.begin(), cells.end(), c) != cells.end(); };
  REQUIRE(through(exact.cells, Cell{1, wall}));

  int learned = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    IcacoConfig c;
    c.local_search_depth = 0;  // the colony alone: no local search to carry it across
    // Every iteration: learning the long way round takes the colony alone up to ~60 iterations,
    // more than the default's convergence stop allows a stagnant stretch (with the local search
    // on, the default preset below finds it long before).
    c.stop_after_stagnant_iterations = 0;
    const Plan p = Icaco(c).plan(w.problem(), {}, seed);
    check_plan_is_honest(w, p);
    INFO("seed " << seed << " first " << p.convergence.front() << " last " << p.convergence.back() << " optimum " << exact.cost);
    // The first iterations' best goes through the threat, as the heuristic says; the colony
    // then learns the long way: its convergence curve falls, and it ends near the optimum.
    CHECK(p.convergence.front() > 1.1 * exact.cost);
    CHECK(p.convergence.back() < p.convergence.front());
    CHECK(p.best_iteration > 1);
    if (p.cost <= 1.02 * exact.cost && through(p.cells, Cell{1, wall})) ++learned;
  }
  CHECK(learned >= 4);
  // The default preset (local search on) ends at the optimum.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Plan p = Icaco().plan(w.problem(), {}, seed);
    CHECK(std::abs(p.cost - exact.cost) <= kCostTieTolerance * exact.cost);
  }
}
