#include "hexnav/mission_planner/icaco.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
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

bool finite_positive(double v) { return v > 0.0 && v < std::numeric_limits<double>::infinity(); }
bool finite_non_negative(double v) { return v >= 0.0 && v < std::numeric_limits<double>::infinity(); }

// Pheromone deposits divide by F; a zero-cost path (all weights zero) must not give inf.
double safe_cost(double f) { return std::max(f, std::numeric_limits<double>::min()); }

// log(eta^beta * phi_j) for every (cell, move, turn class), shifted per cell so the largest
// entry of a cell is 1 after exp: the roulette only needs ratios between the moves of one
// cell, and the shift keeps d_jE^(-3 beta) * N(0, sigma) far from the line above underflow.
std::vector<double> icaco_weights(const detail::ColonyGraph& g, const IcacoConfig& c, double sigma) {
  const Grid& grid = g.map->grid();
  const double spacing = grid.spacing_m();
  const Vec2 start = grid.center(grid.cell(g.start));
  const Vec2 goal = grid.center(grid.cell(g.goal));
  const int dirs = g.dirs;
  const int classes = g.turn_classes;
  double min_move = std::numeric_limits<double>::infinity();
  for (double m : g.move_cost) min_move = std::min(min_move, m);
  min_move = safe_cost(min_move);
  std::vector<double> d_goal(static_cast<std::size_t>(g.cells), 0.0);
  std::vector<double> log_phi(static_cast<std::size_t>(g.cells), 0.0);
  for (int j = 0; j < g.cells; ++j) {
    if (!g.map->is_free(j)) continue;
    const Vec2 p = grid.center(grid.cell(j));
    d_goal[static_cast<std::size_t>(j)] = distance(p, goal) / spacing;
    const double off_line = detail::distance_to_segment(p, start, goal) / spacing / sigma;
    log_phi[static_cast<std::size_t>(j)] = -0.5 * off_line * off_line;  // the constant cancels
  }
  std::vector<double> bend(static_cast<std::size_t>(classes));
  for (int k = 0; k < classes; ++k) {
    bend[static_cast<std::size_t>(k)] = (k > 0 ? c.turn_cost : 0.0) + c.turn_angle_cost_per_rad * g.turn_angle_rad(k);
  }
  std::vector<double> weight(static_cast<std::size_t>(g.cells * dirs * classes), 0.0);
  const double kNone = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < g.cells; ++i) {
    if (!g.map->is_free(i)) continue;
    double top = kNone;
    const auto row = static_cast<std::size_t>(i * dirs * classes);
    for (int d = 0; d < dirs; ++d) {
      const int j = g.neighbor[static_cast<std::size_t>(i * dirs + d)];
      for (int k = 0; k < classes; ++k) {
        double lw = kNone;
        if (j >= 0 && j != g.goal) {  // the goal is taken at once, never weighed
          const double dj = d_goal[static_cast<std::size_t>(j)];
          lw = -c.beta * std::log(dj * dj * dj + bend[static_cast<std::size_t>(k)]) +
               log_phi[static_cast<std::size_t>(j)];
          if (c.move_cost_exponent > 0.0) {
            lw -= c.move_cost_exponent * std::log(g.move_cost[static_cast<std::size_t>(i * dirs + d)] / min_move);
          }
        }
        weight[row + static_cast<std::size_t>(d * classes + k)] = lw;
        top = std::max(top, lw);
      }
    }
    if (top == kNone) continue;
    for (int e = 0; e < dirs * classes; ++e) {
      double& w = weight[row + static_cast<std::size_t>(e)];
      w = w == kNone ? 0.0 : std::exp(w - top);
    }
  }
  return weight;
}

struct IcacoPolicy {
  detail::Colony& colony;
  const IcacoConfig& config;
  detail::LocalSearch* local_search;
  double tau_max;
  int stagnant = 0;

  void improve(detail::AntPath& iteration_best) {
    if (local_search != nullptr && iteration_best.valid()) local_search->improve(iteration_best);
  }

  void update(int it, int iterations, const detail::AntPath& ib, const detail::AntPath& gb, bool improved) {
    // A cap from walk_cap_factor is a guess at how far a good walk goes; while no ant has
    // arrived at all the guess was too short for this map, so double it (up to no cap).
    const int uncapped = colony.graph().uncapped_walk();
    if (!gb.valid() && colony.walk_step_cap() < uncapped) {
      colony.set_walk_step_cap(std::min(uncapped, 2 * colony.walk_step_cap()));
    }
    // Eq. 11 with w1 falling linearly from 1 (first iteration) to 0 (last).
    const double w1 = iterations > 1 ? 1.0 - static_cast<double>(it - 1) / (iterations - 1) : 1.0;
    const double w2 = 1.0 - w1;
    colony.evaporate(1.0 - config.rho);
    if (ib.valid() && w1 > 0.0) colony.deposit(ib, w1 * config.q / safe_cost(ib.cost));
    if (gb.valid() && w2 > 0.0) colony.deposit(gb, w2 * config.q / safe_cost(gb.cost));
    if (gb.valid()) tau_max = config.q / (config.rho * safe_cost(gb.cost));
    if (config.mmas_bounds && gb.valid()) colony.clamp(tau_max * config.mmas_min_ratio, tau_max);
    if (config.restart_after_stagnant_iterations > 0) {
      stagnant = improved ? 0 : stagnant + 1;
      if (stagnant >= config.restart_after_stagnant_iterations) {
        colony.set_all(tau_max);
        stagnant = 0;
      }
    }
  }
};

}  // namespace

IcacoConfig IcacoConfig::paper() {
  IcacoConfig c;
  c.alpha = 1.5;
  c.beta = 7.0;
  c.rho = 0.3;
  c.q = 1.0;
  c.turn_cost = 0.5;
  c.turn_angle_cost_per_rad = 0.5;
  c.centre_line_sigma_spacings = 1.0;
  c.iterations = 100;
  c.ants = 0;
  c.walk_step_cap = 0;
  c.walk_cap_factor = 0.0;
  c.centre_line_sigma_per_distance = 0.0;
  c.mmas_bounds = false;
  c.restart_after_stagnant_iterations = 0;
  c.local_search_depth = 0;
  c.move_cost_exponent = 0.0;
  c.threads = 1;
  return c;
}

std::optional<std::string> IcacoConfig::validate() const {
  if (!finite_non_negative(alpha)) return bad("alpha", "finite and >= 0", alpha);
  if (!finite_non_negative(beta)) return bad("beta", "finite and >= 0", beta);
  if (!(rho > 0.0 && rho <= 1.0)) return bad("rho", "in (0, 1]", rho);
  if (!finite_positive(q)) return bad("q", "finite and > 0", q);
  if (!finite_non_negative(turn_cost)) return bad("turn_cost", "finite and >= 0", turn_cost);
  if (!finite_non_negative(turn_angle_cost_per_rad)) {
    return bad("turn_angle_cost_per_rad", "finite and >= 0", turn_angle_cost_per_rad);
  }
  if (!finite_positive(centre_line_sigma_spacings)) {
    return bad("centre_line_sigma_spacings", "finite and > 0", centre_line_sigma_spacings);
  }
  if (!finite_non_negative(centre_line_sigma_per_distance)) {
    return bad("centre_line_sigma_per_distance", "finite and >= 0", centre_line_sigma_per_distance);
  }
  if (!finite_non_negative(move_cost_exponent)) return bad("move_cost_exponent", "finite and >= 0", move_cost_exponent);
  if (iterations < 1) return bad("iterations", ">= 1", iterations);
  if (ants < 0) return bad("ants", ">= 0 (0: free cells / 6)", ants);
  if (!(walk_cap_factor == 0.0 || (walk_cap_factor >= 1.0 && walk_cap_factor < 1e6))) {
    return bad("walk_cap_factor", "0 (off) or in [1, 1e6)", walk_cap_factor);
  }
  if (walk_step_cap < 0) return bad("walk_step_cap", ">= 0 (0: 2 x free cells)", walk_step_cap);
  if (mmas_bounds && !(mmas_min_ratio > 0.0 && mmas_min_ratio < 1.0)) {
    return bad("mmas_min_ratio", "in (0, 1)", mmas_min_ratio);
  }
  if (restart_after_stagnant_iterations < 0) {
    return bad("restart_after_stagnant_iterations", ">= 0 (0: off)", restart_after_stagnant_iterations);
  }
  if (local_search_depth < 0 || local_search_depth > 6) return bad("local_search_depth", "in [0, 6]", local_search_depth);
  if (local_search_line_window < 2) return bad("local_search_line_window", ">= 2", local_search_line_window);
  if (threads < 1 || threads > 64) return bad("threads", "in [1, 64]", threads);
  if (parallel_min_work < 0) return bad("parallel_min_work", ">= 0", static_cast<double>(parallel_min_work));
  return std::nullopt;
}

Plan Icaco::plan(const Problem& problem, const Bounds& bounds, std::uint64_t seed, const ProgressFn& progress) const {
  const auto t0 = std::chrono::steady_clock::now();
  Plan early;
  if (detail::precheck(problem, bounds, config_.validate(), t0, early)) return early;
  const detail::ColonyGraph graph(problem);
  const Grid& grid = problem.map->grid();
  const double start_goal_spacings =
      distance(grid.center(problem.start), grid.center(problem.goal)) / grid.spacing_m();
  const double sigma = std::max(config_.centre_line_sigma_spacings,
                                config_.centre_line_sigma_per_distance * start_goal_spacings);

  detail::ColonySettings settings;
  settings.ants = config_.ants > 0 ? config_.ants : std::max(1, graph.free_count / 6);
  settings.threads = detail::choose_threads(config_.threads, config_.parallel_min_work, settings.ants, graph.free_count);
  settings.walk_step_cap = config_.walk_step_cap > 0 ? config_.walk_step_cap : graph.uncapped_walk();
  if (config_.walk_cap_factor > 0.0) {
    const int by_factor = static_cast<int>(std::ceil(config_.walk_cap_factor * detail::open_grid_moves(grid, problem.start, problem.goal)));
    settings.walk_step_cap = std::min(settings.walk_step_cap, std::max(by_factor, 8));
  }
  settings.alpha = config_.alpha;
  detail::Colony colony(graph, settings, icaco_weights(graph, config_, sigma));

  // Initial pheromone: the MMAS-style tau_max estimate Q / (rho * F), with F estimated from
  // below by the cheapest move times the straight-line distance in moves.
  const double f_estimate = safe_cost(problem.costs->min_edge() * std::max(1.0, start_goal_spacings));
  const double tau0 = config_.q / (config_.rho * f_estimate);
  colony.set_all(tau0);

  std::unique_ptr<detail::LocalSearch> local_search;
  if (config_.local_search_depth > 0) {
    local_search = std::make_unique<detail::LocalSearch>(graph, config_.local_search_depth, config_.local_search_line_window);
  }
  IcacoPolicy policy{colony, config_, local_search.get(), tau0, 0};
  const int iterations = std::min(config_.iterations, bounds.max_iterations);
  return detail::run_colony(colony, bounds, seed, iterations, progress, t0, policy);
}

}  // namespace hexnav::planner
