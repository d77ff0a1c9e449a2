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

// Parameters of the classic cellular ant colony (paper eq. 7-8, section 6.1 / Table 1).
// The defaults are the paper's.
struct CacoConfig {
  double alpha = 1.0;  // pheromone exponent
  double beta = 7.0;   // heuristic exponent
  double rho = 0.3;    // evaporation per iteration, in (0, 1]
  double q = 1.0;      // pheromone intensity Q
  int ants = 50;
  int iterations = 100;
  int walk_step_cap = 0;  // moves per walk, backtracks included; 0: 2 x free cells (never binds)
  int threads = 1;
  long long parallel_min_work = 20000;  // ants x free cells below which one thread is used
  // eta of eq. 7: 1 / d_jE, the distance from the neighbour to the goal (true, ours), or
  // 1 / d_ij, the distance between the two cells of the move (false, the paper's words; on a
  // hex grid every move has the same d_ij, so eta guides nothing).
  bool eta_to_goal = true;
  // A walk in a dead end (Fig. 3) steps back (true, ours) or the ant dies there (false).
  bool backtrack = true;

  // hexnav's CACO baseline: 50 ants, eta to the goal, dead ends backtrack (stronger than the
  // paper's, docs/model.md "Readings").
  static CacoConfig paper() { return {}; }
  // The paper's words: Table 1's 55 ants, eq. 7's eta = 1 / d_ij; dead ends still backtrack.
  static CacoConfig table1() {
    CacoConfig c;
    c.ants = 55;
    c.eta_to_goal = false;
    return c;
  }
  Result<void> validate() const;
};

// A named CACO baseline (docs/model.md "Readings"): caco (paper(), ours), caco-die (ours,
// ants die in dead ends), caco-paper (table1()), caco-paper-die (table1(), ants die).
struct CacoReading {
  std::string_view name;
  std::string_view reads;
  CacoConfig config;
};
const std::vector<CacoReading>& caco_readings();
std::optional<CacoConfig> caco_reading(std::string_view name);

// CacoConfig's parameter table (common/param_table.hpp): validate(), the CLI's ranges,
// docs/mission-planner.md#parameters.
const params::Table<CacoConfig>& caco_params();

// The baseline: eta_j = 1 / d_jE (spacings), every ant deposits Q / L_k (L_k its length in
// km) on its edges after evaporation; same walk, tabu and dead-end rules as ICACO. The best
// path is tracked by F (sum of EdgeCosts), like ICACO's. Works on hex and square8 grids.
class Caco {
 public:
  explicit Caco(CacoConfig config = CacoConfig::paper()) : config_(config) {}

  const CacoConfig& config() const { return config_; }

  Plan plan(const Problem& problem, const Bounds& bounds, std::uint64_t seed,
            const ProgressFn& progress = {}) const;

 private:
  CacoConfig config_;
};

}  // namespace hexnav::planner
