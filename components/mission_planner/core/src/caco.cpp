#include "hexnav/mission_planner/caco.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "ant_colony.hpp"

namespace hexnav::planner {

namespace {

std::string bad(const char* field, const char* rule, double value) {
  std::ostringstream out;
  out << field << " must be " << rule << ", got " << value;
  return out.str();
}

// log(eta^beta) = -beta * log(d_jE), shifted per cell like ICACO's table (no turn term, so
// every turn class holds the same value).
std::vector<double> caco_weights(const detail::ColonyGraph& g, double beta) {
  const Grid& grid = g.map->grid();
  const Vec2 goal = grid.center(grid.cell(g.goal));
  const int dirs = g.dirs;
  const int classes = g.turn_classes;
  std::vector<double> weight(static_cast<std::size_t>(g.cells * dirs * classes), 0.0);
  std::vector<double> lw(static_cast<std::size_t>(dirs));
  const double kNone = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.cells; ++i) {
    if (!g.map->is_free(i)) continue;
    double top = kNone;
    for (int d = 0; d < dirs; ++d) {
      const int j = g.neighbor[static_cast<std::size_t>(i * dirs + d)];
      double v = kNone;
      if (j >= 0 && j != g.goal) v = -beta * std::log(distance(grid.center(grid.cell(j)), goal) / grid.spacing_m());
      lw[static_cast<std::size_t>(d)] = v;
      top = std::max(top, v);
    }
    if (top == kNone) continue;
    for (int d = 0; d < dirs; ++d) {
      const double v = lw[static_cast<std::size_t>(d)];
      const double w = v == kNone ? 0.0 : std::exp(v - top);
      for (int k = 0; k < classes; ++k) weight[static_cast<std::size_t>((i * dirs + d) * classes + k)] = w;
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

std::optional<std::string> CacoConfig::validate() const {
  const double inf = std::numeric_limits<double>::infinity();
  if (!(alpha >= 0.0 && alpha < inf)) return bad("alpha", "finite and >= 0", alpha);
  if (!(beta >= 0.0 && beta < inf)) return bad("beta", "finite and >= 0", beta);
  if (!(rho > 0.0 && rho <= 1.0)) return bad("rho", "in (0, 1]", rho);
  if (!(q > 0.0 && q < inf)) return bad("q", "finite and > 0", q);
  if (ants < 1) return bad("ants", ">= 1", ants);
  if (iterations < 1) return bad("iterations", ">= 1", iterations);
  if (walk_step_cap < 0) return bad("walk_step_cap", ">= 0 (0: 2 x free cells)", walk_step_cap);
  if (threads < 1 || threads > 64) return bad("threads", "in [1, 64]", threads);
  if (parallel_min_work < 0) return bad("parallel_min_work", ">= 0", static_cast<double>(parallel_min_work));
  return std::nullopt;
}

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
  detail::Colony colony(graph, settings, caco_weights(graph, config_.beta));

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
