#include "hexnav/mission_planner/planner.hpp"

#include <chrono>
#include <cstdio>
#include <limits>
#include <string>

#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/exact.hpp"

namespace hexnav::planner {

namespace {

// Keeps a plan's cells only when they are a path to fly: status ok, or with anytime a run the
// deadline ended (its best path so far; a cancelled run never flies: it was superseded).
// Otherwise no cells, and the message reads "<status>: <why>".
void keep_flyable(Plan& plan, bool anytime = false) {
  const bool flies = !plan.cells.empty() &&
                     (plan.status == Status::ok || (anytime && plan.status == Status::deadline_exceeded));
  if (!flies) {
    plan.cells.clear();
    plan.cost = std::numeric_limits<double>::infinity();
  }
  plan.message = plan.status == Status::ok && flies
                     ? ""
                     : std::string(to_string(plan.status)) + (plan.message.empty() ? "" : ": " + plan.message);
}

// A mission planner's plan that names whose path it is and why (docs/mission-planner.md#what-flies),
// when it has one.
Plan flown_plan(Plan plan, const char* flown, std::string why) {
  keep_flyable(plan);
  if (!plan.cells.empty()) {
    plan.flown = flown;
    plan.flown_why = std::move(why);
  }
  return plan;
}

std::string fixed3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

double cells_cost(const Problem& problem, const std::vector<Cell>& cells) {
  const Grid& grid = problem.map->grid();
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < cells.size(); ++k) {
    for (int d = 0; d < grid.direction_count(); ++d) {
      if (grid.neighbor(cells[k], d) == cells[k + 1]) {
        sum += problem.costs->edge(grid.index(cells[k]), d);
        break;
      }
    }
  }
  return sum;
}

}  // namespace

Plan plan_anytime(const Icaco& colony, const Problem& problem, const Bounds& bounds, std::uint64_t seed,
                  const ProgressFn& progress) {
  Plan plan = colony.plan(problem, bounds, seed, progress);
  if (plan.status != Status::deadline_exceeded || !plan.cells.empty()) return plan;
  // No ant arrived in time: the exact path (a Dijkstra costs ~1/1000 of a colony run).
  Bounds exact_bounds;
  exact_bounds.cancel = bounds.cancel;
  Plan exact = plan_exact(problem, exact_bounds);
  if (exact.cells.empty()) return plan;  // cancelled meanwhile, or no path at all: the colony's word
  exact.status = Status::deadline_exceeded;
  exact.message = kExactFallbackMessage;
  exact.iterations = plan.iterations;
  exact.walks = plan.walks;
  exact.failed_walks = plan.failed_walks;
  exact.convergence = std::move(plan.convergence);
  exact.iteration_best = std::move(plan.iteration_best);
  exact.runtime_ms += plan.runtime_ms;
  return exact;
}

Planner icaco_planner(double deadline_ms, double max_gap_pct) {
  return [deadline_ms, max_gap_pct](const Problem& problem, const Bounds& given, std::uint64_t seed, const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    const Icaco colony;
    Bounds bounds = given;
    const bool anytime = deadline_ms > 0.0;
    if (anytime) {
      const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double, std::milli>(deadline_ms));
      bounds.deadline = bounds.deadline ? std::min(*bounds.deadline, deadline) : deadline;
    }
    Plan plan = plan_anytime(colony, problem, bounds, seed, progress);  // without a deadline: the colony's plan
    const bool fallback = plan.message == kExactFallbackMessage;
    keep_flyable(plan, anytime);
    if (fallback) {
      plan.message = kExactFallbackMessage;
      plan.flown = "exact";
      plan.flown_why = plan.message;
    } else if (!plan.cells.empty()) {
      const std::optional<double> gap_pct = plan.gap_pct();
      const std::string gap = gap_pct ? fixed3(*gap_pct) + " %" : std::string("unknown");
      if (gap_pct && *gap_pct > max_gap_pct && !plan.optimum_cells.empty()) {
        plan.colony_gap_pct = gap_pct;
        plan.cells = plan.optimum_cells;
        plan.cost = cells_cost(problem, plan.cells);  // within kCostTieTolerance of the optimum: gap 0
        plan.flown = "exact";
        plan.flown_why = "ICACO's gap " + gap + " > max_gap_pct " + fixed3(max_gap_pct) + " %: the exact fewest-turn path";
      } else {
        plan.flown = "icaco";
        plan.flown_why = "ICACO's plan: gap " + gap + " <= max_gap_pct " + fixed3(max_gap_pct) + " %";
      }
    }
    plan.runtime_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  };
}

Planner icaco_planner(const IcacoConfig& config) {
  return [config](const Problem& problem, const Bounds& bounds, std::uint64_t seed, const ProgressFn& progress) {
    return flown_plan(Icaco(config).plan(problem, bounds, seed, progress), "icaco", "ICACO's plan with the given preset (no fallback)");
  };
}

Planner caco_planner() {
  return [](const Problem& problem, const Bounds& bounds, std::uint64_t seed, const ProgressFn& progress) {
    return flown_plan(Caco().plan(problem, bounds, seed, progress), "caco", "CACO's plan (no certificate)");
  };
}

Planner exact_planner() {
  return [](const Problem& problem, const Bounds& bounds, std::uint64_t, const ProgressFn&) {
    return flown_plan(plan_exact(problem, bounds), "exact", "the exact planner was asked for");
  };
}

}  // namespace hexnav::planner
