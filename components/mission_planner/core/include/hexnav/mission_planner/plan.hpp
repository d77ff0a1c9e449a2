#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/result.hpp"

namespace hexnav::planner {

// A global planning request: a map, the cost of every move on it, start and goal cells.
// The planner does not own them; they outlive the call.
struct Problem {
  const Map* map = nullptr;
  const EdgeCosts* costs = nullptr;
  Cell start;
  Cell goal;
};

// Every planner call is bounded (Nav2's max_iterations / deadline / cancel pattern).
struct Bounds {
  int max_iterations = 100;  // ant colonies: iterations to run at most; exact: unused
  std::optional<std::chrono::steady_clock::time_point> deadline;  // stop when passed
  const std::atomic<bool>* cancel = nullptr;                       // stop when set
};

// A deadline `budget` from now (the anytime replan's bound: docs/mission-planner.md#anytime-replans).
inline Bounds within(std::chrono::steady_clock::duration budget, const std::atomic<bool>* cancel = nullptr) {
  Bounds b;
  b.deadline = std::chrono::steady_clock::now() + budget;
  b.cancel = cancel;
  return b;
}

enum class Status : std::uint8_t {
  ok,                 // a path was found (for ant colonies: the best found within the bounds)
  no_path,            // the goal cannot be reached, or no ant reached it
  cancelled,          // the cancel flag was set; cells holds the best found so far, if any
  deadline_exceeded,  // the deadline passed; cells holds the best found so far, if any
  invalid_request,    // null map/costs, start/goal off the grid or on an obstacle, bad config
};
std::string_view to_string(Status status);

// What a planner returns. cost is the sum of EdgeCosts along cells (= CostModel::polyline of
// the cell centres), +inf when no path was found.
struct Plan {
  Status status = Status::no_path;
  std::string message;      // why, when status is not ok
  std::vector<Cell> cells;  // start .. goal; empty when none was found
  double cost = std::numeric_limits<double>::infinity();
  int best_iteration = 0;  // 1-based iteration that found `cells` (0 for the exact planner)
  int iterations = 0;      // iterations run
  // The colony stopped before its last iteration because its best had not improved for
  // IcacoConfig::stop_after_stagnant_iterations iterations (converged), not by the bounds.
  bool converged = false;
  std::vector<double> convergence;     // best-so-far cost after each iteration (+inf before any)
  std::vector<double> iteration_best;  // best cost of each iteration's ants (+inf: none arrived)
  std::int64_t walks = 0;              // ant walks started
  std::int64_t failed_walks = 0;       // walks that backtracked to the start or hit the step cap
  double runtime_ms = 0.0;
  // The exact optimum F of the problem when the planner knows it (plan_exact; ICACO computes it
  // by the exact search beside the colony, which the ants never read), so any path it returns, complete or cut
  // short by the deadline, carries a certified gap. nullopt: unknown (CACO).
  std::optional<double> optimum_cost;
  // The fewest turns of any path of F optimum_cost (within kCostTieTolerance, exact.hpp), when
  // the planner knows it (plan_exact; ICACO runs it beside the colony): what the plan's own turns
  // are certified against. nullopt: unknown (CACO, plan_exact's cost_only objective).
  std::optional<int> optimum_turns;
  // That fewest-turn optimal path (start .. goal) when known: the mission planner flies it when
  // the plan's gap is too large (docs/mission-planner.md "What flies"). Empty otherwise.
  std::vector<Cell> optimum_cells;
  // What flies, set by the mission planners (planner.hpp: icaco_planner, caco_planner,
  // exact_planner) when cells holds a path: whose path it is ("icaco", "exact", "caco") and why
  // (docs/mission-planner.md "What flies"). Empty from the algorithms themselves.
  std::string flown;
  std::string flown_why;
  // ICACO's own certified gap when its plan did not fly and the exact path did (that one's is 0).
  std::optional<double> colony_gap_pct;

  // (cost - optimum) / optimum in percent (0 when both are 0); nullopt when there is no path or
  // no optimum.
  std::optional<double> gap_pct() const;
  // The deadline ended the run and cells are the best path found by then.
  bool deadline_hit() const { return status == Status::deadline_exceeded && !cells.empty(); }
};

// Two paths whose F differ by at most this, relative to the optimum, are equally cheap (a tie):
// F is a sum of the same edge costs in another order on tied paths, so real ties differ by
// ~1e-15. It is the hit criterion of the docs too (a plan within it is at the optimum, gap 0),
// and the exact planner's tolerance when it looks for the fewest turns among optimal paths.
inline constexpr double kCostTieTolerance = 1e-9;

// The certified gap of a path of F `cost` to the exact optimum `optimum`, in percent: >= 0, 0
// when both are 0 or the cost is within kCostTieTolerance of the optimum; nullopt without an
// optimum or with an infinite cost (no path).
inline std::optional<double> certified_gap_pct(double cost, std::optional<double> optimum) {
  if (!optimum || !(cost < std::numeric_limits<double>::infinity())) return std::nullopt;
  if (*optimum <= 0.0) return cost <= 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  if (cost <= *optimum * (1.0 + kCostTieTolerance)) return 0.0;
  return 100.0 * (cost - *optimum) / *optimum;
}

inline std::optional<double> Plan::gap_pct() const {
  if (cells.empty()) return std::nullopt;
  return certified_gap_pct(cost, optimum_cost);
}

// Called on the calling thread after each iteration (for progress display).
struct Progress {
  int iteration = 0;
  int max_iterations = 0;
  double best_cost = std::numeric_limits<double>::infinity();
};
using ProgressFn = std::function<void(const Progress&)>;

// Checks a Problem before planning: map and costs present and consistent, start and goal on
// the grid and free. Ok, or an Error naming the field and what is wrong with it.
Result<void> check_problem(const Problem& problem);

}  // namespace hexnav::planner
