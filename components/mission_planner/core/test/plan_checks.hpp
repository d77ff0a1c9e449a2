#pragma once

// Catch2 checks shared by the ant colonies' tests.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "hexnav/common/path.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "test_worlds.hpp"

namespace hexnav::planner::testing {

// A plan that says ok carries a valid start-to-goal path whose reported cost is F through the
// cell centres, never below the exact optimum, with a consistent convergence record.
inline void check_plan_is_honest(const World& w, const Plan& plan) {
  REQUIRE(plan.status == Status::ok);
  const auto valid = validate_path(w.map, plan.cells, w.start, w.goal);
  INFO((valid.ok() ? std::string("valid") : valid.error().to_string()));
  REQUIRE(valid.ok());
  CHECK(std::abs(path_metrics(w.map, w.model, plan.cells).cost.cost - plan.cost) <= 1e-9 * plan.cost);
  CHECK(plan.cost >= plan_exact(w.problem()).cost * (1 - 1e-12));
  REQUIRE(plan.iterations >= 1);
  REQUIRE(plan.convergence.size() == static_cast<std::size_t>(plan.iterations));
  REQUIRE(plan.iteration_best.size() == static_cast<std::size_t>(plan.iterations));
  CHECK(plan.convergence.back() == plan.cost);
  // Non-increasing; an equally cheap best (1e-12 relative) with fewer turns may replace the best
  // (IcacoConfig::prefer_fewer_turns).
  for (std::size_t i = 1; i < plan.convergence.size(); ++i) {
    CHECK(plan.convergence[i] <= plan.convergence[i - 1] * (1 + 1e-12));
  }
  CHECK(plan.best_iteration >= 1);
  CHECK(plan.best_iteration <= plan.iterations);
  CHECK(plan.convergence[static_cast<std::size_t>(plan.best_iteration - 1)] == plan.cost);
}

}  // namespace hexnav::planner::testing
