// The one place that knows the planner classes and their configs; everything else in the CLI
// talks PlannerSpec.
#include <chrono>
#include <string>

#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/mission_planner/planner.hpp"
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

std::optional<std::string> check_reading(const PlannerSpec& spec) {
  if (spec.reading.empty()) return std::nullopt;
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
    return "--reading " + spec.reading + ": the exact planner has no readings";
  }
  if (known) return std::nullopt;
  return "--reading " + spec.reading + ": not a reading of " + std::string(to_string(spec.algo)) + " (" + names + ")";
}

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
  if (auto bad = check_reading(spec)) return bad;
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
    if (c.wall_distance) s += ", d_jE around walls";
    if (c.goal_pull_distance > 0) s += ", d^power grows beyond " + num(c.goal_pull_distance) + " spacings";
    if (c.centre_line_sigma_per_distance > 0) s += ", wide sigma " + num(c.centre_line_sigma_per_distance) + " x distance";
    if (c.move_cost_exponent > 0) s += ", move cost^" + num(c.move_cost_exponent);
    if (c.mmas_bounds) s += ", MMAS bounds " + num(c.mmas_min_ratio);
    if (c.walk_cap_factor > 0) s += ", walk cap " + num(c.walk_cap_factor) + "x";
    if (c.restart_after_stagnant_iterations > 0) s += ", restart " + std::to_string(c.restart_after_stagnant_iterations);
    if (c.stop_after_stagnant_iterations > 0) {
      s += ", ends " + std::to_string(c.stop_after_stagnant_iterations) + " iterations after its last new best";
    }
    if (c.local_search_depth > 0) {
      s += ", local search " + std::to_string(c.local_search_depth) + " within " + std::to_string(c.local_search_span) + " moves";
    }
    if (c.prefer_fewer_turns) s += ", fewer turns at equal F";
    if (c.goal_distance_power != 3.0) s += ", d^" + num(c.goal_distance_power);
    if (c.turn_angle_in_degrees) s += ", theta in degrees";
    if (!c.backtrack) s += ", no backtracking";
    return s;
  }
  if (spec.algo == Algo::caco) {
    const planner::CacoConfig c = caco_config(spec);
    return "alpha " + num(c.alpha) + ", beta " + num(c.beta) + ", rho " + num(c.rho) + ", Q " + num(c.q) +
           ", ants " + std::to_string(c.ants) + (c.eta_to_goal ? ", eta 1/d_jE" : ", eta 1/d_ij") +
           (c.backtrack ? "" : ", no backtracking");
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
