#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <string>

#include "hexnav/common/path.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "plan_checks.hpp"
#include "test_worlds.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;


TEST_CASE("CacoConfig is Table 1 and validates", "[caco]") {
  const CacoConfig c = CacoConfig::paper();
  CHECK(c.alpha == 1.0);
  CHECK(c.beta == 7.0);
  CHECK(c.rho == 0.3);
  CHECK(c.q == 1.0);
  CHECK(c.ants == 50);
  CHECK(c.iterations == 100);
  CHECK(c.validate().ok());
  CacoConfig bad;
  bad.ants = 0;
  CHECK_THAT(error_text(bad.validate()), Catch::StartsWith("ants"));
  bad = CacoConfig{};
  bad.rho = 1.5;
  CHECK_THAT(error_text(bad.validate()), Catch::StartsWith("rho"));
  auto w = random_world(Layout::hex, 8, 8, 1, 0.1, 0);
  const Plan p = Caco(bad).plan(w->problem(), {}, 1);
  CHECK(p.status == Status::invalid_request);
  CHECK_THAT(p.message, Catch::Contains("rho"));
}

TEST_CASE("CACO returns valid paths on hex and square8 grids", "[caco]") {
  for (const Layout layout : {Layout::hex, Layout::square8}) {
    int planned = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      auto w = blob_world(layout, 18, 18, seed, 4, 3);
      if (!w->map.reachable(w->start, w->goal)) continue;
      ++planned;
      INFO(to_string(layout) << " seed " << seed);
      const Plan plan = Caco().plan(w->problem(), {}, seed);
      check_plan_is_honest(*w, plan);
      CHECK(plan.walks == 50LL * plan.iterations);
    }
    CHECK(planned >= 2);  // the worlds skipped as unreachable must not leave nothing checked
  }
  // The library's square8 scenario (tests run with the source tree: it must be found).
  const auto sq = scenario_world("u-trap-20-square8");
  REQUIRE(sq != nullptr);
  check_plan_is_honest(*sq, Caco().plan(sq->problem(), {}, 1));
}

TEST_CASE("CACO: same seed, same result, with one thread or two", "[caco]") {
  auto w = blob_world(Layout::hex, 20, 20, 5, 5, 3);
  CacoConfig one;
  CacoConfig two;
  two.threads = 2;
  two.parallel_min_work = 0;
  const Plan a = Caco(one).plan(w->problem(), {}, 9);
  const Plan b = Caco(two).plan(w->problem(), {}, 9);
  CHECK(a.cells == b.cells);
  CHECK(a.cost == b.cost);
  CHECK(a.convergence == b.convergence);
  CHECK(a.iteration_best == b.iteration_best);
  CHECK(a.failed_walks == b.failed_walks);
}

TEST_CASE("CACO honours the bounds and reports no path", "[caco]") {
  auto w = blob_world(Layout::hex, 20, 20, 6, 5, 3);
  Bounds few;
  few.max_iterations = 4;
  const Plan p = Caco().plan(w->problem(), few, 1);
  CHECK(p.iterations == 4);
  CHECK(p.convergence.size() == 4);

  std::atomic<bool> cancel{true};
  Bounds c;
  c.cancel = &cancel;
  CHECK(Caco().plan(w->problem(), c, 1).status == Status::cancelled);

  Bounds late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::milliseconds(1);
  CHECK(Caco().plan(w->problem(), late, 1).status == Status::deadline_exceeded);

  Map walled = w->map;
  for (int col = 0; col < 20; ++col) walled.set_obstacle({10, col});
  const EdgeCosts costs(walled, w->model);
  const Plan none = Caco().plan(Problem{&walled, &costs, w->start, w->goal}, {}, 1);
  CHECK(none.status == Status::no_path);
  CHECK(none.cells.empty());
}
