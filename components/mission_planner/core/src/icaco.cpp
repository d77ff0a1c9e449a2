#include "hexnav/mission_planner/icaco.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "ant_colony.hpp"
#include "hexnav/common/param_table.hpp"
#include "hexnav/mission_planner/exact.hpp"

namespace hexnav::planner {

namespace {

// Pheromone deposits divide by F; a zero-cost path (all weights zero) must not give inf.
double safe_cost(double f) { return std::max(f, std::numeric_limits<double>::min()); }

// log(eta^beta * phi_j) for every (cell, move, turn class), shifted per cell so the largest
// entry of a cell is 1 after exp: the roulette only needs ratios between the moves of one
// cell, and the shift keeps d_jE^(-3 beta) * N(0, sigma) far from the line above underflow.
// walls: the length-only distance to the goal around the obstacles, in spacings
// (IcacoConfig::wall_distance), else null (Euclidean d_jE).
std::vector<double> icaco_weights(const detail::ColonyGraph& g, const IcacoConfig& c, double sigma,
                                  const std::vector<double>* walls) {
  const Grid& grid = g.map->grid();
  const double spacing = grid.spacing_m();
  const Vec2 start = grid.center(grid.cell(g.start));
  const Vec2 goal = grid.center(grid.cell(g.goal));
  const int dirs = g.dirs;
  // One turn class when the weight does not depend on the turn (no turn terms): a table
  // 1/turn_classes the size (Colony reads either layout).
  const bool turns = c.turn_cost != 0.0 || c.turn_angle_cost_per_rad != 0.0;
  const int classes = turns ? g.turn_classes : 1;
  double min_move = std::numeric_limits<double>::infinity();
  for (double m : g.move_cost) min_move = std::min(min_move, m);
  min_move = safe_cost(min_move);
  std::vector<double> d_goal(static_cast<std::size_t>(g.cells), 0.0);
  std::vector<double> log_phi(static_cast<std::size_t>(g.cells), 0.0);
  for (int j = 0; j < g.cells; ++j) {
    if (!g.map->is_free(j)) continue;
    const Vec2 p = grid.center(grid.cell(j));
    d_goal[static_cast<std::size_t>(j)] = walls != nullptr ? (*walls)[static_cast<std::size_t>(j)] : distance(p, goal) / spacing;
    const double off_line = detail::distance_to_segment(p, start, goal) / spacing / sigma;
    log_phi[static_cast<std::size_t>(j)] = -0.5 * off_line * off_line;  // the constant cancels
  }
  double power = c.goal_distance_power;
  if (c.goal_pull_distance > 0.0) {
    const double sg = distance(start, goal) / spacing;
    power *= std::max(1.0, sg / c.goal_pull_distance);
  }
  std::vector<double> bend(static_cast<std::size_t>(classes));
  for (int k = 0; k < classes; ++k) {
    const double angle = g.turn_angle_rad(k) * (c.turn_angle_in_degrees ? 180.0 / std::numbers::pi : 1.0);
    bend[static_cast<std::size_t>(k)] = (k > 0 ? c.turn_cost : 0.0) + c.turn_angle_cost_per_rad * angle;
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
        if (j >= 0 && j != g.goal && d_goal[static_cast<std::size_t>(j)] < std::numeric_limits<double>::infinity()) {
          // Eq. 9 (and eq. 10's phi_j), in log space.
          const double dj = d_goal[static_cast<std::size_t>(j)];
          const double dp = power == 3.0 ? dj * dj * dj : std::pow(dj, power);
          lw = -c.beta * std::log(dp + bend[static_cast<std::size_t>(k)]) +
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
  double best_cost = std::numeric_limits<double>::infinity();  // of the iteration bests so far
  std::vector<int> straightened_from;  // the last path straightened, and what it gave
  detail::AntPath straightened_to;

  void improve(detail::AntPath& iteration_best) {
    if (local_search == nullptr || !iteration_best.valid()) return;
    local_search->improve(iteration_best);
    // A candidate for the global best: fewer turns at the same F (or a cheaper way of one turn).
    // Only then: it tries every short stretch against every one-turn way.
    // A converged colony hands in the same path every iteration: straighten it once.
    if (config.prefer_fewer_turns && iteration_best.cost <= best_cost * (1.0 + 1e-12)) {
      if (iteration_best.cells == straightened_from) {
        iteration_best.assign(straightened_to);
      } else {
        straightened_from = iteration_best.cells;
        local_search->straighten(iteration_best);
        straightened_to.assign(iteration_best);
      }
    }
    best_cost = std::min(best_cost, iteration_best.cost);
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
  c.max_ants = 0;
  c.walk_cap_factor = 0.0;
  c.centre_line_sigma_per_distance = 0.0;
  c.mmas_bounds = false;
  c.restart_after_stagnant_iterations = 0;
  c.stop_after_stagnant_iterations = 0;
  c.local_search_depth = 0;
  c.move_cost_exponent = 0.0;
  c.wall_distance = false;
  c.goal_pull_distance = 0.0;
  c.prefer_fewer_turns = false;
  c.threads = 1;
  return c;
}

const std::vector<IcacoReading>& icaco_readings() {
  static const std::vector<IcacoReading> readings = [] {
    const auto make = [](bool sigma, bool degrees, bool d1, bool die) {
      IcacoConfig c = IcacoConfig::paper();
      if (sigma) c.centre_line_sigma_per_distance = 0.25;
      if (degrees) c.turn_angle_in_degrees = true;
      if (d1) c.goal_distance_power = 1.0;
      if (die) c.backtrack = false;
      return c;
    };
    constexpr std::string_view kSigma =
        "eq. 10: phi follows N(0, 1) of the distance to the centre line; read with sigma = 0.25 x the start-goal "
        "distance (cells), not one cell";
    constexpr std::string_view kDegrees = "eq. 9: psi multiplies the turning angle; read in degrees, not radians";
    constexpr std::string_view kD1 = "eq. 9: d_jE^3; read as d_jE (the cube as a typo)";
    return std::vector<IcacoReading>{
        {"paper", "Table 2 and eq. 9-11 word for word: d^3, theta in radians, N(0, 1) in cells, dead ends backtrack",
         "nothing", make(false, false, false, false)},
        {"paper-sigma", kSigma, "centre_line_sigma_per_distance 0.25", make(true, false, false, false)},
        {"paper-degrees", kDegrees, "turn_angle_in_degrees", make(false, true, false, false)},
        {"paper-d1", kD1, "goal_distance_power 1", make(false, false, true, false)},
        {"paper-sigma-degrees", "paper-sigma and paper-degrees together", "both", make(true, true, false, false)},
        {"paper-sigma-d1", "paper-sigma and paper-d1 together", "both", make(true, false, true, false)},
        {"paper-d1-degrees", "paper-d1 and paper-degrees together", "both", make(false, true, true, false)},
        {"paper-sigma-d1-degrees", "all three readings of eq. 9 and 10 together", "all three",
         make(true, true, true, false)},
        {"paper-die", "section 3.1: ICACO's changes are to solve CACO's deadlock, no step back is described; an ant "
                      "in a dead end dies",
         "backtrack false", make(false, false, false, true)},
    };
  }();
  return readings;
}

std::optional<IcacoConfig> icaco_reading(std::string_view name) {
  for (const IcacoReading& r : icaco_readings()) {
    if (r.name == name) return r.config;
  }
  return std::nullopt;
}

const params::Table<IcacoConfig>& icaco_params() {
  using params::Range;
  using C = IcacoConfig;
  static const params::Table<IcacoConfig> table = [] {
    params::Table<C> t("icaco");
    t.add("alpha", "", &C::alpha, Range::at_least(0), "paper Table 2 (1.5); tuned", "pheromone exponent");
    t.add("beta", "", &C::beta, Range::at_least(0), "paper Table 2", "heuristic exponent");
    t.add("rho", "", &C::rho, Range::left_open(0, 1), "paper Table 2", "evaporation per iteration");
    t.add("q", "", &C::q, Range::above(0), "paper Table 2", "pheromone intensity Q");
    t.add("turn_cost", "spacings^3", &C::turn_cost, Range::at_least(0), "paper Table 2 (phi)", "eq. 9: per turn, added to d_jE^3");
    t.add("turn_angle_cost_per_rad", "1/rad", &C::turn_angle_cost_per_rad, Range::at_least(0), "paper Table 2 (psi)",
          "eq. 9: per radian of turn");
    t.add("centre_line_sigma_spacings", "spacings", &C::centre_line_sigma_spacings, Range::above(0), "paper eq. 10",
          "sigma of the centre-line density N(0, sigma)");
    t.add("iterations", "", &C::iterations, Range::closed(1, 1000000), "paper Table 2", "colony iterations");
    t.add("ants", "", &C::ants, Range::at_least(1).or_off(0, "free cells / 6"), "paper Table 2", "ants per iteration");
    t.add("max_ants", "", &C::max_ants, Range::at_least(1).or_off(0, "no limit"), "ours (paper: no limit)",
          "ants per iteration at most, when ants is free cells / 6");
    t.add("walk_step_cap", "", &C::walk_step_cap, Range::at_least(1).or_off(0, "2 x free cells"), "ours",
          "moves per walk, backtracks included");
    t.add("walk_cap_factor", "", &C::walk_cap_factor, Range::right_open(1, 1e6).or_off(0, "off"), "ours",
          "a walk fails after this many times the open-grid moves from start to goal (doubles while no ant arrives)");
    t.add("move_cost_exponent", "", &C::move_cost_exponent, Range::at_least(0), "ours (0: off)",
          "a move's weight is multiplied by (F_min / F_ij)^this");
    t.add("centre_line_sigma_per_distance", "", &C::centre_line_sigma_per_distance, Range::at_least(0), "ours (0: off)",
          "sigma = max(centre_line_sigma_spacings, this x the start-goal distance in spacings)");
    t.add("mmas_bounds", "", &C::mmas_bounds, Range{}, "ours", "MAX-MIN Ant System bounds on the pheromone");
    t.add("mmas_min_ratio", "", &C::mmas_min_ratio, Range::open(0, 1), "ours", "tau in [this x tau_max, tau_max]");
    t.add("restart_after_stagnant_iterations", "", &C::restart_after_stagnant_iterations, Range::at_least(0), "ours (0: off)",
          "reset the pheromone to tau_max after this many iterations without a new best");
    t.add("stop_after_stagnant_iterations", "", &C::stop_after_stagnant_iterations, Range::at_least(1).or_off(0, "every iteration"),
          "ours (paper: off)", "the run ends once the best has not improved for this many iterations in a row (converged)");
    t.add("local_search_depth", "", &C::local_search_depth, Range::closed(0, 6), "ours (0: off)",
          "detours of up to this many moves improve each iteration's best");
    t.add("local_search_line_window", "", &C::local_search_line_window, Range::at_least(2), "ours",
          "straight-line shortcuts replace stretches of at most this many path cells");
    t.add("local_search_span", "", &C::local_search_span, Range::closed(2, 10), "ours (rule: <= 10)",
          "the local search reworks a path only between two of its cells at most this many moves apart");
    t.add("wall_distance", "", &C::wall_distance, Range{}, "ours (paper: off)",
          "eq. 9's d_jE around the walls (length-only breadth-first search from the goal, no threat cost), not the straight line");
    t.add("prefer_fewer_turns", "", &C::prefer_fewer_turns, Range{}, "ours (paper: off)",
          "of two bests of equal F (1e-12 relative), keep the one with fewer turns");
    t.add("threads", "", &C::threads, Range::closed(1, 64), "ours", "threads the ants walk on");
    t.add("parallel_min_work", "", &C::parallel_min_work, Range::at_least(0), "ours",
          "ants x free cells below which one thread is used");
    t.add("goal_distance_power", "", &C::goal_distance_power, Range::closed(0, 6), "paper eq. 9 (3); a reading",
          "eta = 1 / (d_jE^this + cost(bend))");
    t.add("goal_pull_distance", "spacings", &C::goal_pull_distance, Range::at_least(1).or_off(0, "fixed power"), "ours (paper: off)",
          "the power of d_jE is goal_distance_power x max(1, start-goal distance / this): the same pull per step on any map size");
    t.add("turn_angle_in_degrees", "", &C::turn_angle_in_degrees, Range{}, "a reading (paper: no unit)",
          "eq. 9's theta in degrees (else radians)");
    t.add("backtrack", "", &C::backtrack, Range{}, "ours (paper: not described)",
          "an ant in a dead end steps back (else it dies)");
    return t;
  }();
  return table;
}

Result<void> IcacoConfig::validate() const { return icaco_params().validate(*this); }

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
  if (config_.ants == 0 && config_.max_ants > 0) settings.ants = std::min(settings.ants, config_.max_ants);
  settings.threads = detail::choose_threads(config_.threads, config_.parallel_min_work, settings.ants, graph.free_count);
  settings.walk_step_cap = config_.walk_step_cap > 0 ? config_.walk_step_cap : graph.uncapped_walk();
  if (config_.walk_cap_factor > 0.0) {
    const int by_factor = static_cast<int>(std::ceil(config_.walk_cap_factor * detail::open_grid_moves(grid, problem.start, problem.goal)));
    settings.walk_step_cap = std::min(settings.walk_step_cap, std::max(by_factor, 8));
  }
  settings.alpha = config_.alpha;
  settings.backtrack = config_.backtrack;
  settings.prefer_fewer_turns = config_.prefer_fewer_turns;
  settings.stop_after_stagnant = config_.stop_after_stagnant_iterations;
  // The walls distance (lengths only: the obstacles, never the threats), once per plan.
  const std::vector<double> walls = config_.wall_distance ? detail::length_to_goal(graph) : std::vector<double>{};
  detail::Colony colony(graph, settings, icaco_weights(graph, config_, sigma, config_.wall_distance ? &walls : nullptr));

  // Initial pheromone: the MMAS-style tau_max estimate Q / (rho * F), with F estimated from
  // below by the cheapest move times the straight-line distance in moves.
  const double f_estimate = safe_cost(problem.costs->min_edge() * std::max(1.0, start_goal_spacings));
  const double tau0 = config_.q / (config_.rho * f_estimate);
  colony.set_all(tau0);

  std::unique_ptr<detail::LocalSearch> local_search;
  if (config_.local_search_depth > 0) {
    local_search = std::make_unique<detail::LocalSearch>(graph, config_.local_search_depth, config_.local_search_line_window,
                                                         config_.local_search_span);
  }
  // The exact search beside the colony, never inside it: its optimum F, fewest turns and path
  // only certify the plan (Plan::optimum_cost, optimum_turns) and are the flight's fallback
  // (docs/mission-planner.md "What flies"); the colony never reads them, and they never end
  // its run (it ends on its own convergence, stop_after_stagnant_iterations). It answers to the cancel flag,
  // not the deadline: a deadline cut-short plan still gets its certificate.
  Bounds exact_bounds;
  exact_bounds.cancel = bounds.cancel;
  Plan exact = plan_exact(problem, exact_bounds);
  const std::optional<double> optimum = exact.status == Status::ok ? exact.optimum_cost : std::nullopt;
  IcacoPolicy policy{colony, config_, local_search.get(), tau0, 0, std::numeric_limits<double>::infinity(), {}, {}};
  const int iterations = std::min(config_.iterations, bounds.max_iterations);
  Plan plan = detail::run_colony(colony, bounds, seed, iterations, progress, t0, policy, optimum,
                                 optimum ? exact.optimum_turns : std::nullopt);
  if (optimum) {
    plan.optimum_turns = exact.optimum_turns;
    plan.optimum_cells = std::move(exact.cells);
  }
  return plan;
}

}  // namespace hexnav::planner
