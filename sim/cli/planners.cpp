// The one place that knows the planner classes and their configs; everything else in the CLI
// talks PlannerSpec.
#include <chrono>
#include <string>

#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/viz/svg.hpp"
#include "support.hpp"

namespace hexnav::cli {

namespace {

// Flags that override a preset's values; IcacoConfig and CacoConfig name them alike.
template <typename Config>
Config with_overrides(Config c, const PlannerSpec& spec) {
  if (spec.alpha) c.alpha = *spec.alpha;
  if (spec.beta) c.beta = *spec.beta;
  if (spec.rho) c.rho = *spec.rho;
  if (spec.ants) c.ants = *spec.ants;
  if (spec.iterations > 0) c.iterations = spec.iterations;
  if (spec.threads > 0) c.threads = spec.threads;
  return c;
}

planner::IcacoConfig icaco_config(const PlannerSpec& spec) {
  return with_overrides(spec.preset == Preset::paper ? planner::IcacoConfig::paper() : planner::IcacoConfig::defaults(), spec);
}

// CACO has one setting, the paper's (Table 1); --preset does not change it.
planner::CacoConfig caco_config(const PlannerSpec& spec) { return with_overrides(planner::CacoConfig::paper(), spec); }

std::string num(double v) { return viz::format_number(v, 3); }

}  // namespace

int effective_iterations(const PlannerSpec& spec) {
  switch (spec.algo) {
    case Algo::icaco: return icaco_config(spec).iterations;
    case Algo::caco: return caco_config(spec).iterations;
    case Algo::exact: return 0;
  }
  return 0;
}

std::optional<std::string> check_spec(const PlannerSpec& spec) {
  switch (spec.algo) {
    case Algo::icaco: return icaco_config(spec).validate();
    case Algo::caco: return caco_config(spec).validate();
    case Algo::exact: return std::nullopt;
  }
  return std::nullopt;
}

std::string describe_config(const PlannerSpec& spec, const planner::Problem& problem) {
  const int free_cells = problem.map != nullptr ? problem.map->free_count() : 0;
  if (spec.algo == Algo::icaco) {
    const planner::IcacoConfig c = icaco_config(spec);
    const bool capped = c.ants == 0 && c.max_ants > 0 && free_cells / 6 > c.max_ants;
    const int ants = c.ants > 0 ? c.ants : capped ? c.max_ants : free_cells / 6;
    std::string s = "alpha " + num(c.alpha) + ", beta " + num(c.beta) + ", rho " + num(c.rho) + ", Q " + num(c.q) +
                    ", phi " + num(c.turn_cost) + ", psi " + num(c.turn_angle_cost_per_rad) + ", ants " +
                    std::to_string(ants) + (c.ants > 0 ? "" : capped ? " (max_ants)" : " (free/6)");
    if (c.geodesic_heuristic) s += ", geodesic eta";
    if (c.centre_line_sigma_per_distance > 0) s += ", wide sigma";
    if (c.move_cost_exponent > 0) s += ", move cost^" + num(c.move_cost_exponent);
    if (c.mmas_bounds) s += ", MMAS bounds " + num(c.mmas_min_ratio);
    if (c.walk_cap_factor > 0) s += ", walk cap " + num(c.walk_cap_factor) + "x";
    if (c.restart_after_stagnant_iterations > 0) s += ", restart " + std::to_string(c.restart_after_stagnant_iterations);
    if (c.local_search_depth > 0) s += ", local search " + std::to_string(c.local_search_depth);
    return s;
  }
  if (spec.algo == Algo::caco) {
    const planner::CacoConfig c = caco_config(spec);
    return "alpha " + num(c.alpha) + ", beta " + num(c.beta) + ", rho " + num(c.rho) + ", Q " + num(c.q) +
           ", ants " + std::to_string(c.ants);
  }
  return "Dijkstra";
}

planner::Plan run_planner(const PlannerSpec& spec, const planner::Problem& problem, std::uint64_t seed,
                          const planner::ProgressFn& progress) {
  planner::Bounds bounds;
  if (spec.deadline_ms > 0.0) {
    bounds = planner::within(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double, std::milli>(spec.deadline_ms)));
    bounds.stop_at_optimum = true;
  }
  switch (spec.algo) {
    case Algo::icaco: {
      const planner::Icaco p(icaco_config(spec));
      bounds.max_iterations = p.config().iterations;
      return p.plan(problem, bounds, seed, progress);
    }
    case Algo::caco: {
      const planner::Caco p(caco_config(spec));
      bounds.max_iterations = p.config().iterations;
      return p.plan(problem, bounds, seed, progress);
    }
    case Algo::exact:
      return planner::plan_exact(problem, bounds);
  }
  return {};
}

}  // namespace hexnav::cli
