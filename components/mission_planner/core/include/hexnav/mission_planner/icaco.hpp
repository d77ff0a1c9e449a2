#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/mission_planner/plan.hpp"

namespace hexnav::params {
template <typename C>
class Table;
}  // namespace hexnav::params

namespace hexnav::planner {

// Parameters of ICACO (paper section 3, Table 2; docs/mission-planner.md). A default-
// constructed config is the tuned preset (defaults()); paper() is Table 2 with every
// extension off. No field feeds the colony a shortest path of F (docs/model.md). Distances are in grid spacings ("cells"), as in the paper's heuristic.
struct IcacoConfig {
  // Table 2 parameters (values here are the tuned ones; see paper()).
  double alpha = 1.0;                    // pheromone exponent
  double beta = 7.0;                     // heuristic exponent
  double rho = 0.3;                      // evaporation per iteration, in (0, 1]
  double q = 1.0;                        // pheromone intensity Q
  double turn_cost = 0.5;                // phi of eq. 9, per turn, added to d_jE^3 (spacings^3)
  double turn_angle_cost_per_rad = 0.5;  // psi of eq. 9, per radian of turn
  double centre_line_sigma_spacings = 1.0;  // sigma of the N(0, sigma) of eq. 10, in spacings
  int iterations = 100;
  int ants = 0;           // per iteration; 0: free cells / 6 (the paper's rule)
  int walk_step_cap = 0;  // moves per walk, backtracks included; 0: 2 x free cells (never binds)
  // At most this many ants per iteration when `ants` is 0 (free cells / 6 grows with the map:
  // 11 000+ at 300x300, where walks are the whole run time). 0: no limit (the paper's rule).
  int max_ants = 30;

  // Extensions beyond the paper, each a separate switch (all off in paper()).
  // Caps each walk at this many times the fewest moves from start to goal on an open grid
  // (forward moves and backtracks both count); a capped ant fails. Wandering ants are the
  // bulk of the run time on large maps and never carry a good path. While no ant has arrived
  // yet, the cap doubles after every iteration (a winding map needs longer walks). 0: off
  // (walk_step_cap).
  double walk_cap_factor = 2.5;
  // Classic ACO's local heuristic 1/d_ij generalised to the objective: the move's weight is
  // multiplied by (F_min / F_ij)^this, with F_ij the move's cost (length and threat exposure) and F_min
  // the cheapest move on the map. 0: off.
  double move_cost_exponent = 3.5;
  // Wider differential search: sigma = max(centre_line_sigma_spacings, this x the start-goal
  // distance in spacings). 0: off.
  double centre_line_sigma_per_distance = 0.25;
  // MAX-MIN Ant System bounds: tau in [mmas_min_ratio * tau_max, tau_max], tau_max =
  // Q / (rho * F(global best)).
  bool mmas_bounds = true;
  double mmas_min_ratio = 0.2;
  // Reset the pheromone to tau_max after this many iterations without a new global best.
  // 0: off.
  int restart_after_stagnant_iterations = 25;
  // End the run once the global best has not improved for this many iterations in a row (the
  // colony's own convergence test: it reads nothing but its own best). 0: off (every iteration
  // runs, as in the paper). 30: a converged colony on the library and unseen maps finds nothing
  // new after that (docs/mission-planner.md "Tuning"); it is the default's main saving.
  int stop_after_stagnant_iterations = 30;
  // Improve each iteration's best path with detours of up to this many moves (LocalSearch).
  // 0: off.
  int local_search_depth = 3;
  // The local search's straight-line shortcut replaces stretches of at most this many path
  // cells (longer ones are rarely straight lines on a map with obstacles, and trying them
  // costs O(n^2) lines per pass).
  int local_search_line_window = 8;
  // The local search reworks a path only between two of its cells at most this many moves
  // apart along it (at most 10: the rule of docs/model.md "The colony is never handed the
  // answer"; a search over whole paths would be a shortest-path search).
  int local_search_span = 10;
  // eq. 9's d_jE measured around the walls: the fewest-length way from j to the goal over free
  // cells (one breadth-first search from the goal per plan, on move lengths only: it knows the
  // obstacles, never the threat zones), instead of the straight line through them. Cells that
  // cannot reach the goal weigh 0. false: the paper's Euclidean d_jE.
  bool wall_distance = true;
  // Among paths of equal F (within 1e-12 relative) the colony keeps the one with fewer turns as
  // its iteration and global best (the paper's second criterion, Table 3). false: the first found.
  bool prefer_fewer_turns = true;
  // Ants walk on up to `threads` threads, but only when ants x free cells reaches
  // parallel_min_work (below that the synchronisation costs more than it saves).
  int threads = 2;
  long long parallel_min_work = 200000;

  // Readings of the paper's ambiguous sentences (docs/model.md "Readings"); the defaults are
  // the literal reading, in every preset. The power of d_jE in eq. 9 (the paper's 3; 1 reads
  // it as a plain distance).
  double goal_distance_power = 3.0;
  // Scale-free pull (ours, 0: off): the power of d_jE grows with the map as
  // goal_distance_power x max(1, start-goal distance in spacings / this). eq. 9's d^-3beta pulls
  // each step by ((d+1)/d)^(3 beta) ~ e^(21/d): strong at 20 cells, nearly nothing at 300, where
  // the ants wander until the walk cap kills them (random-300: 12.3 % above the optimum without,
  // at the optimum with 40). 0: the paper's fixed power.
  double goal_pull_distance = 40.0;
  // The unit of theta in eq. 9's psi * theta: radians (false) or degrees (true).
  bool turn_angle_in_degrees = false;
  // A walk in a dead end (Fig. 3) steps back (true) or the ant dies there (false).
  bool backtrack = true;

  // Table 2 exactly: alpha 1.5, beta 7, rho 0.3, Q 1, phi 0.5, psi 0.5, 100 iterations,
  // ants = free cells / 6, N(0, 1), one thread, no extensions.
  static IcacoConfig paper();
  // The tuned preset: IcacoConfig{}.
  static IcacoConfig defaults() { return {}; }

  // Ok when usable, else an Error naming the bad field (icaco_params()).
  Result<void> validate() const;
};

// A named reading of the paper's ICACO (docs/model.md "Readings"): Table 2 with the paper's
// ambiguous parts read one way. `reads` paraphrases the sentence read, `changes` says what
// differs from the literal reading "paper".
struct IcacoReading {
  std::string_view name;
  std::string_view reads;
  std::string_view changes;
  IcacoConfig config;
};
// paper (literal, IcacoConfig::paper()), paper-sigma, paper-degrees, paper-d1, their
// combinations and paper-die; each starts from IcacoConfig::paper().
const std::vector<IcacoReading>& icaco_readings();
// The reading's config, nullopt for an unknown name.
std::optional<IcacoConfig> icaco_reading(std::string_view name);

// IcacoConfig's parameter table (common/param_table.hpp): validate(), the CLI's ranges,
// docs/mission-planner.md#parameters.
const params::Table<IcacoConfig>& icaco_params();

// Improved cellular ant colony optimisation (paper section 3, docs/model.md "Global planning"): ants walk
// from start to goal (tabu, dead-end backtracking) choosing neighbours by
// tau^alpha * eta^beta * phi_j with eta_j = 1 / (d_jE^3 + phi*turn + psi*theta) and phi_j the
// N(0, sigma) density of j's distance to the start-goal line; pheromone on undirected edges
// follows the adaptive update of eq. 11. Costs are F = sum of EdgeCosts. The paper preset is
// exactly that (d_jE Euclidean); the default preset measures d_jE around the walls (a
// length-only search from the goal: it knows the obstacles, never the threats), weighs the move's
// own F (move_cost_exponent), bounds the pheromone (MAX-MIN), restarts on stagnation, keeps the
// fewer-turn best of equal F and improves iteration bests by a local search that reworks only
// stretches of at most 10 moves. No preset is handed the answer: the exact planner runs beside
// the colony only to certify the plan (Plan::optimum_cost, optimum_turns, optimum_cells) and to
// stop a run that asks to stop at the optimum (docs/model.md, "The colony is never handed the answer").
class Icaco {
 public:
  explicit Icaco(IcacoConfig config = IcacoConfig::defaults()) : config_(config) {}

  const IcacoConfig& config() const { return config_; }

  // Same seed, same Plan, whatever the thread count. An invalid config gives
  // Status::invalid_request naming the field.
  Plan plan(const Problem& problem, const Bounds& bounds, std::uint64_t seed,
            const ProgressFn& progress = {}) const;

 private:
  IcacoConfig config_;
};

}  // namespace hexnav::planner
