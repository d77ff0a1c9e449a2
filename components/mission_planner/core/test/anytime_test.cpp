// Anytime plans (docs/mission-planner.md#anytime-replans): the exact optimum ICACO computes up
// front, the certified gap of whatever path it returns, stopping at the certified optimum, and
// icaco_planner's deadline. Behaviour only: no assertion depends on how fast anything ran.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "hexnav/common/path.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/mission_planner/replan.hpp"
#include "plan_checks.hpp"
#include "test_worlds.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;

namespace {

bool at_optimum(double cost, double optimum) { return std::abs(cost - optimum) <= 1e-9 * optimum; }

// A path's F through the cell centres.
double f_of(const World& w, const std::vector<Cell>& cells) { return path_metrics(w.map, w.model, cells).cost.cost; }

}  // namespace

TEST_CASE("ICACO reports the exact optimum and a certified gap", "[icaco][anytime]") {
  for (const std::uint64_t map_seed : {2, 5, 9}) {
    auto w = blob_world(Layout::hex, 24, 24, map_seed, 7, 4);
    const Plan exact = plan_exact(w->problem());
    REQUIRE(exact.status == Status::ok);
    REQUIRE(exact.optimum_cost);
    CHECK(std::abs(*exact.optimum_cost - exact.cost) <= kCostTieTolerance * exact.cost);
    CHECK(exact.gap_pct() == 0.0);
    for (const std::uint64_t seed : {1, 2, 3}) {
      IcacoConfig c;
      c.iterations = 5;  // few: some runs end above the optimum
      const Plan p = Icaco(c).plan(w->problem(), {}, seed);
      check_plan_is_honest(*w, p);
      REQUIRE(p.optimum_cost);
      CHECK(std::abs(*p.optimum_cost - exact.cost) <= 1e-9 * exact.cost);
      const auto gap = p.gap_pct();
      REQUIRE(gap);
      CHECK(*gap >= 0.0);
      CHECK(std::abs(*gap - 100.0 * (p.cost - exact.cost) / exact.cost) <= 1e-6);
      if (at_optimum(p.cost, exact.cost)) CHECK(*gap <= 1e-7);
    }
  }
}

TEST_CASE("The convergence stop ends a run on its own best alone, never on the optimum", "[icaco][anytime]") {
  // The default preset ends once its best has stood for stop_after_stagnant_iterations. The run
  // up to there is the full run's (the same seed walks the same ants), so the stop only cuts
  // iterations off; and it never looks at the certified optimum: a run whose best is already
  // optimal goes on for the whole stagnant stretch.
  auto w = u_trap_world(20);
  const Plan exact = plan_exact(w->problem());
  IcacoConfig every = IcacoConfig::defaults();
  every.stop_after_stagnant_iterations = 0;
  int stopped = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const Plan full = Icaco(every).plan(w->problem(), {}, seed);
    const Plan early = Icaco().plan(w->problem(), {}, seed);
    check_plan_is_honest(*w, early);
    INFO("seed " << seed << " early " << early.iterations << " best " << early.best_iteration);
    REQUIRE(early.iterations <= full.iterations);
    for (int it = 0; it < early.iterations; ++it) {
      CHECK(early.convergence[static_cast<std::size_t>(it)] == full.convergence[static_cast<std::size_t>(it)]);
    }
    CHECK_FALSE(full.converged);
    CHECK(full.iterations == every.iterations);
    if (early.converged) {
      ++stopped;
      CHECK(early.iterations == early.best_iteration + IcacoConfig::defaults().stop_after_stagnant_iterations);
      // Not the iteration that reached the optimum: the colony does not know it is there.
      CHECK(early.iterations > early.best_iteration);
    }
    CHECK(early.cost >= exact.cost * (1 - 1e-12));
  }
  CHECK(stopped >= 1);
}

TEST_CASE("ICACO with a deadline returns a valid path with its gap, or the exact one", "[icaco][anytime]") {
  // 60 x 60: far more work than any deadline below allows on any machine, unless the colony
  // converges first (then the answer is its converged plan, with its certified gap).
  auto w = blob_world(Layout::hex, 60, 60, 4, 20, 8);
  const Plan exact = plan_exact(w->problem());
  REQUIRE(exact.status == Status::ok);
  for (const double deadline_ms : {1e-6, 5.0, 30.0}) {
    INFO("deadline " << deadline_ms << " ms");
    const Plan a = icaco_planner(deadline_ms)(w->map, w->model, w->start, w->goal, 1);
    REQUIRE_FALSE(a.cells.empty());
    REQUIRE(validate_path(w->map, a.cells, w->start, w->goal).ok());
    REQUIRE(a.gap_pct());
    CHECK(*a.gap_pct() >= 0.0);
    const double f = f_of(*w, a.cells);
    CHECK(std::abs(*a.gap_pct() - 100.0 * (f - exact.cost) / exact.cost) <= 1e-6);
    if (at_optimum(f, exact.cost)) CHECK(*a.gap_pct() <= 1e-7);
    if (!a.deadline_hit()) CHECK(a.message.empty());
    if (a.deadline_hit()) CHECK_FALSE(a.message.empty());
  }
  // A deadline that has passed before the first iteration: no ant walked, the exact path.
  const Plan gone = icaco_planner(1e-6)(w->map, w->model, w->start, w->goal, 1);
  CHECK(gone.deadline_hit());
  CHECK(gone.cells == exact.cells);
  CHECK(gone.gap_pct() == 0.0);
  CHECK(gone.message.find("exact path") != std::string::npos);
}

TEST_CASE("ICACO with a deadline it does not reach answers as without one", "[icaco][anytime]") {
  auto w = u_trap_world(20);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Plan free_run = icaco_planner()(w->map, w->model, w->start, w->goal, seed);
    // An hour: the run ends by its iterations or at the certified optimum, never by the clock.
    const Plan bounded = icaco_planner(3.6e6)(w->map, w->model, w->start, w->goal, seed);
    CHECK(bounded.cells == free_run.cells);
    CHECK_FALSE(bounded.deadline_hit());
    CHECK(bounded.message.empty());
    REQUIRE(bounded.gap_pct());
    CHECK(*bounded.gap_pct() >= 0.0);
  }
}

TEST_CASE("A deadline or a cancel mid-run keeps the best path found so far", "[icaco][anytime]") {
  auto w = blob_world(Layout::hex, 30, 30, 2, 8, 4);
  IcacoConfig c;
  c.threads = 1;
  // The deadline is set from the progress callback, after iteration 2 (so the test does not
  // depend on the machine's speed): the run stops before iteration 3 with iteration 2's best.
  Bounds b;
  b.max_iterations = 100;
  const Plan p = Icaco(c).plan(w->problem(), b, 1, [&](const Progress& pr) {
    if (pr.iteration == 2) b.deadline = std::chrono::steady_clock::now() - std::chrono::milliseconds(1);
  });
  CHECK(p.status == Status::deadline_exceeded);
  CHECK(p.iterations == 2);
  REQUIRE_FALSE(p.cells.empty());
  CHECK(validate_path(w->map, p.cells, w->start, w->goal).ok());
  REQUIRE(p.gap_pct());
  CHECK(*p.gap_pct() >= 0.0);
}

TEST_CASE("plan_anytime answers the exact plan when no ant arrived by the deadline, else the colony's", "[icaco][anytime]") {
  auto w = blob_world(Layout::hex, 40, 40, 3, 12, 5);
  const Plan exact = plan_exact(w->problem());
  REQUIRE(exact.status == Status::ok);
  const Icaco colony;
  // A deadline already passed: the colony stops before its first iteration.
  Bounds gone;
  gone.deadline = std::chrono::steady_clock::now() - std::chrono::milliseconds(1);
  const Plan cut = colony.plan(w->problem(), gone, 3);
  REQUIRE(cut.status == Status::deadline_exceeded);
  REQUIRE(cut.cells.empty());
  const Plan p = plan_anytime(colony, w->problem(), gone, 3);
  CHECK(p.status == Status::deadline_exceeded);
  CHECK(p.message == kExactFallbackMessage);
  CHECK(p.cells == exact.cells);
  CHECK(p.cost == exact.cost);
  REQUIRE(p.gap_pct());
  CHECK(*p.gap_pct() == 0.0);
  CHECK(p.iterations == 0);
  // No deadline: the colony's plan, untouched.
  Bounds none;
  const Plan free_run = colony.plan(w->problem(), none, 3);
  const Plan same = plan_anytime(colony, w->problem(), none, 3);
  CHECK(same.status == free_run.status);
  CHECK(same.cells == free_run.cells);
  CHECK(same.convergence == free_run.convergence);
  CHECK(same.message == free_run.message);
  // Cancelled: no fallback (a cancelled run was superseded), the colony's empty answer.
  std::atomic<bool> cancel{true};
  Bounds cancelled;
  cancelled.cancel = &cancel;
  const Plan c = plan_anytime(colony, w->problem(), cancelled, 3);
  CHECK(c.status == Status::cancelled);
  CHECK(c.cells.empty());
}
