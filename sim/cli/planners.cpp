// The one place that knows the planner classes and their configs; everything else in the CLI
// talks PlannerSpec.
#include <chrono>
#include <string>

#include "hexnav/common/param_table.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/mission_planner/planner.hpp"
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
  planner::IcacoConfig base = spec.preset == Preset::paper ? planner::IcacoConfig::paper() : planner::IcacoConfig::defaults();
  if (!spec.reading.empty()) {
    if (auto r = planner::icaco_reading(spec.reading)) base = *r;  // check_spec rejects unknown names
  }
  planner::IcacoConfig c = with_overrides(base, spec);
  if (spec.phi) c.turn_cost = *spec.phi;
  if (spec.psi) c.turn_angle_cost_per_rad = *spec.psi;
  if (spec.sigma_per_distance) c.centre_line_sigma_per_distance = *spec.sigma_per_distance;
  return c;
}

// CACO: --preset does not change it; a reading (caco, caco-paper, ...) picks the baseline.
planner::CacoConfig caco_config(const PlannerSpec& spec) {
  planner::CacoConfig base = planner::CacoConfig::paper();
  if (!spec.reading.empty()) {
    if (auto r = planner::caco_reading(spec.reading)) base = *r;
  }
  return with_overrides(base, spec);
}

Result<void> check_reading(const PlannerSpec& spec) {
  if (spec.reading.empty()) return {};
  std::string names;
  bool known = false;
  if (spec.algo == Algo::icaco) {
    for (const auto& r : planner::icaco_readings()) {
      names += (names.empty() ? "" : " | ") + std::string(r.name);
      known = known || r.name == spec.reading;
    }
  } else if (spec.algo == Algo::caco) {
    for (const auto& r : planner::caco_readings()) {
      names += (names.empty() ? "" : " | ") + std::string(r.name);
      known = known || r.name == spec.reading;
    }
  } else {
    return Error{"--reading " + spec.reading, "the exact planner has no readings"};
  }
  if (known) return {};
  return Error{"--reading " + spec.reading, "not a reading of " + std::string(to_string(spec.algo)) + " (" + names + ")", ErrorKind::not_found};
}

}  // namespace

int effective_iterations(const PlannerSpec& spec) {
  switch (spec.algo) {
    case Algo::icaco: return icaco_config(spec).iterations;
    case Algo::caco: return caco_config(spec).iterations;
    case Algo::exact: return 0;
  }
  return 0;
}

Result<void> check_spec(const PlannerSpec& spec) {
  if (Result<void> ok = check_reading(spec); !ok.ok()) return ok;
  switch (spec.algo) {
    case Algo::icaco: return icaco_config(spec).validate();
    case Algo::caco: return caco_config(spec).validate();
    case Algo::exact: return {};
  }
  return {};
}

// The settings from the planners' parameter tables (icaco_params, caco_params): Table 2's
// parameters always, then every one that differs from the paper's preset, in the tables' names.
std::string describe_config(const PlannerSpec& spec, const planner::Problem& problem) {
  const int free_cells = problem.map != nullptr ? problem.map->free_count() : 0;
  if (spec.algo == Algo::icaco) {
    const planner::IcacoConfig c = icaco_config(spec);
    const bool capped = c.ants == 0 && c.max_ants > 0 && free_cells / 6 > c.max_ants;
    const int ants = c.ants > 0 ? c.ants : capped ? c.max_ants : free_cells / 6;
    const std::string rest = planner::icaco_params().describe(
        c, planner::IcacoConfig::paper(), {}, {"alpha", "beta", "rho", "q", "turn_cost", "turn_angle_cost_per_rad", "iterations", "ants"});
    return planner::icaco_params().describe(c, c, {"alpha", "beta", "rho", "q", "turn_cost", "turn_angle_cost_per_rad"}) +
           ", ants " + std::to_string(ants) + (c.ants > 0 ? "" : capped ? " (max_ants)" : " (free/6)") +
           (rest.empty() ? "" : "; " + rest);
  }
  if (spec.algo == Algo::caco) {
    const planner::CacoConfig c = caco_config(spec);
    const std::string rest =
        planner::caco_params().describe(c, planner::CacoConfig::paper(), {}, {"alpha", "beta", "rho", "q", "ants", "iterations"});
    return planner::caco_params().describe(c, c, {"alpha", "beta", "rho", "q", "ants"}) + (rest.empty() ? "" : "; " + rest);
  }
  return "Dijkstra, fewest turns among optimal paths";
}

planner::Planner planner_of(const PlannerSpec& spec) {
  using planner::Bounds;
  using planner::Problem;
  using planner::ProgressFn;
  switch (spec.algo) {
    case Algo::icaco:
      return [p = planner::Icaco(icaco_config(spec))](const Problem& problem, const Bounds& bounds, std::uint64_t seed,
                                                      const ProgressFn& progress) {
        Bounds b = bounds;
        b.max_iterations = p.config().iterations;
        // Anytime as a replan is: the exact path when no ant arrived by the deadline (without
        // one, the colony's plan as it is).
        return planner::plan_anytime(p, problem, b, seed, progress);
      };
    case Algo::caco:
      return [p = planner::Caco(caco_config(spec))](const Problem& problem, const Bounds& bounds, std::uint64_t seed,
                                                    const ProgressFn& progress) {
        Bounds b = bounds;
        b.max_iterations = p.config().iterations;
        return p.plan(problem, b, seed, progress);
      };
    case Algo::exact:
      return [](const Problem& problem, const Bounds& bounds, std::uint64_t, const ProgressFn&) {
        return planner::plan_exact(problem, bounds);
      };
  }
  return {};
}

planner::Plan run_planner(const PlannerSpec& spec, const planner::Problem& problem, std::uint64_t seed,
                          const planner::ProgressFn& progress) {
  planner::Bounds bounds;
  if (spec.deadline_ms > 0.0) {
    bounds = planner::within(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double, std::milli>(spec.deadline_ms)));
  }
  return planner_of(spec)(problem, bounds, seed, progress);
}

}  // namespace hexnav::cli
