#include "hexnav/mission_planner/caco.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "ant_colony.hpp"
#include "hexnav/common/param_table.hpp"

namespace hexnav::planner {

namespace {

// log(eta^beta) = -beta * log(d_jE), shifted per cell like ICACO's table (no turn term: one
// turn class).
// eta_to_goal false: eq. 7's 1 / d_ij, the length of the move in spacings.
std::vector<double> caco_weights(const detail::ColonyGraph& g, double beta, bool eta_to_goal) {
  const Grid& grid = g.map->grid();
  const Vec2 goal = grid.center(grid.cell(g.goal));
  const int dirs = g.dirs;
  std::vector<double> weight(static_cast<std::size_t>(g.cells * dirs), 0.0);
  std::vector<double> lw(static_cast<std::size_t>(dirs));
  const double kNone = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.cells; ++i) {
    if (!g.map->is_free(i)) continue;
    double top = kNone;
    for (int d = 0; d < dirs; ++d) {
      const int j = g.neighbor[static_cast<std::size_t>(i * dirs + d)];
      double v = kNone;
      if (j >= 0 && j != g.goal) {
        const Vec2 to = eta_to_goal ? goal : grid.center(grid.cell(i));
        v = -beta * std::log(distance(grid.center(grid.cell(j)), to) / grid.spacing_m());
      }
      lw[static_cast<std::size_t>(d)] = v;
      top = std::max(top, v);
    }
    if (top == kNone) continue;
    for (int d = 0; d < dirs; ++d) {
      const double v = lw[static_cast<std::size_t>(d)];
      const double w = v == kNone ? 0.0 : std::exp(v - top);
      weight[static_cast<std::size_t>(i * dirs + d)] = w;
    }
  }
  return weight;
}

struct CacoPolicy {
  detail::Colony& colony;
  const CacoConfig& config;

  void improve(detail::AntPath&) {}

  void update(int, int, const detail::AntPath&, const detail::AntPath&, bool) {
    // Eq. 8: evaporate, then every ant that arrived adds Q / L_k, in ant order (serial, so
    // the sums do not depend on the thread count).
    colony.evaporate(1.0 - config.rho);
    const detail::ColonyGraph& g = colony.graph();
    for (int a = 0; a < colony.ants(); ++a) {
      const detail::AntPath& p = colony.ant_path(a);
      if (!p.valid()) continue;
      colony.deposit(p, config.q / std::max(detail::path_length_km(g, p), std::numeric_limits<double>::min()));
    }
  }
};

}  // namespace

const std::vector<CacoReading>& caco_readings() {
  static const std::vector<CacoReading> readings = [] {
    CacoConfig die = CacoConfig::paper();
    die.backtrack = false;
    CacoConfig paper_die = CacoConfig::table1();
    paper_die.backtrack = false;
    return std::vector<CacoReading>{
        {"caco", "ours: 50 ants, eta = 1 / distance to the goal, dead ends backtrack", CacoConfig::paper()},
        {"caco-die", "ours, but an ant in a dead end dies", die},
        {"caco-paper", "eq. 7 and Table 1: 55 ants, eta = 1 / distance between the cells; dead ends backtrack",
         CacoConfig::table1()},
        {"caco-paper-die", "eq. 7 and Table 1, and an ant in a dead end dies (no step back is described)", paper_die},
    };
  }();
  return readings;
}

std::optional<CacoConfig> caco_reading(std::string_view name) {
  for (const CacoReading& r : caco_readings()) {
    if (r.name == name) return r.config;
  }
  return std::nullopt;
}

const params::Table<CacoConfig>& caco_params() {
  using params::Range;
  using C = CacoConfig;
  static const params::Table<CacoConfig> table = [] {
    params::Table<C> t("caco");
    t.add("alpha", "", &C::alpha, Range::at_least(0), "paper Table 1", "pheromone exponent");
    t.add("beta", "", &C::beta, Range::at_least(0), "paper Table 1", "heuristic exponent");
    t.add("rho", "", &C::rho, Range::left_open(0, 1), "paper Table 1", "evaporation per iteration");
    t.add("q", "", &C::q, Range::above(0), "paper Table 1", "pheromone intensity Q");
    t.add("ants", "", &C::ants, Range::at_least(1), "paper 6.1", "ants per iteration");
    t.add("iterations", "", &C::iterations, Range::closed(1, 1000000), "paper 6.1", "colony iterations");
    t.add("walk_step_cap", "", &C::walk_step_cap, Range::at_least(1).or_off(0, "2 x free cells"), "ours",
          "moves per walk, backtracks included");
    t.add("threads", "", &C::threads, Range::closed(1, 64), "ours", "threads the ants walk on");
    t.add("parallel_min_work", "", &C::parallel_min_work, Range::at_least(0), "ours",
          "ants x free cells below which one thread is used");
    t.add("eta_to_goal", "", &C::eta_to_goal, Range{}, "ours (paper eq. 7: between cells)",
          "eta = 1 / distance to the goal (else 1 / distance between the cells)");
    t.add("backtrack", "", &C::backtrack, Range{}, "ours (paper: not described)",
          "an ant in a dead end steps back (else it dies)");
    return t;
  }();
  return table;
}

Result<void> CacoConfig::validate() const { return caco_params().validate(*this); }

Plan Caco::plan(const Problem& problem, const Bounds& bounds, std::uint64_t seed, const ProgressFn& progress) const {
  const auto t0 = std::chrono::steady_clock::now();
  Plan early;
  if (detail::precheck(problem, bounds, config_.validate(), t0, early)) return early;
  const detail::ColonyGraph graph(problem);
  detail::ColonySettings settings;
  settings.ants = config_.ants;
  settings.threads = detail::choose_threads(config_.threads, config_.parallel_min_work, settings.ants, graph.free_count);
  settings.walk_step_cap = config_.walk_step_cap > 0 ? config_.walk_step_cap : graph.uncapped_walk();
  settings.keep_all_paths = true;
  settings.alpha = config_.alpha;
  settings.backtrack = config_.backtrack;
  detail::Colony colony(graph, settings, caco_weights(graph, config_.beta, config_.eta_to_goal));

  // Initial pheromone Q / (rho * L), L the straight start-goal distance in km: the level one
  // ant per edge and iteration would sustain, so early deposits are neither lost nor dominant.
  const Grid& grid = problem.map->grid();
  const double l_km = std::max(distance(grid.center(problem.start), grid.center(problem.goal)) / 1000.0,
                               grid.spacing_m() / 1000.0);
  colony.set_all(config_.q / (config_.rho * l_km));

  CacoPolicy policy{colony, config_};
  const int iterations = std::min(config_.iterations, bounds.max_iterations);
  return detail::run_colony(colony, bounds, seed, iterations, progress, t0, policy);
}

}  // namespace hexnav::planner
