#pragma once

#include <cstdint>
#include <optional>
#include <string>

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

  static CacoConfig paper() { return {}; }
  std::optional<std::string> validate() const;
};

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
