#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/files.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/mission_planner/plan.hpp"
#include "hexnav/mission_planner/planner.hpp"

namespace hexnav::cli {

// Exit statuses (docs/cli.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitNoPath = 1;    // a planner found no path
inline constexpr int kExitBadInput = 2;  // bad flags, bad scenario, unwritable output

bool stderr_is_tty();

// One self-overwriting status line on stderr, for long runs on a terminal. Disabled (does
// nothing) when stderr is not a TTY, so logs and pipes stay clean. Thread-safe; updates are
// throttled to 10 per second because the planners report every iteration.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled = stderr_is_tty());
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }
  void update(std::string_view text, bool force = false);
  void clear();

 private:
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
  std::mutex mutex_;
};

// Outputs are written whole or not at all (common/files.hpp).
using hexnav::write_file_atomic;

enum class Algo : std::uint8_t { icaco, caco, exact };
enum class Preset : std::uint8_t { defaults, paper };
std::string_view to_string(Algo algo);
std::string_view to_string(Preset preset);
std::optional<Algo> algo_from_string(std::string_view name);
std::optional<Preset> preset_from_string(std::string_view name);

// Which planner to run and how. Unset fields take the preset's value.
struct PlannerSpec {
  Algo algo = Algo::icaco;
  Preset preset = Preset::defaults;
  int iterations = 0;  // 0: the preset's (100 in both)
  int threads = 0;     // 0: the planner's default
  std::optional<double> alpha;
  std::optional<double> beta;
  std::optional<double> rho;
  std::optional<int> ants;
  // A named reading (planner::icaco_readings() / caco_readings(), docs/model.md "Readings"):
  // replaces the preset as the base the fields above override. Empty: the preset.
  std::string reading;
  // ICACO only: phi and psi of eq. 9, and sigma per start-goal distance of eq. 10.
  std::optional<double> phi;
  std::optional<double> psi;
  std::optional<double> sigma_per_distance;
  // > 0: each ICACO/CACO run is bounded by a deadline this long after it starts and stops at
  // the certified optimum (the anytime replan's bounds, docs/mission-planner.md#anytime-replans).
  double deadline_ms = 0.0;
};

// Iterations the spec will run (the preset's when iterations is 0; 0 for exact).
int effective_iterations(const PlannerSpec& spec);
// Ok when the spec gives a usable planner config, else an Error at the flag or key that is wrong.
Result<void> check_spec(const PlannerSpec& spec);
// A short description of the effective configuration ("alpha 1.5, beta 7, ..."), for reports.
std::string describe_config(const PlannerSpec& spec, const planner::Problem& problem);
// The planner a spec names, through the one planner interface (planner.hpp): the algorithm's
// own Plan, unfiltered (ICACO anytime as a replan is when spec.deadline_ms > 0). planners.cpp is
// the only file that knows the planner classes.
planner::Planner planner_of(const PlannerSpec& spec);
// One planner call: planner_of(spec) on `problem`, bounded by spec.deadline_ms.
planner::Plan run_planner(const PlannerSpec& spec, const planner::Problem& problem,
                          std::uint64_t seed, const planner::ProgressFn& progress = {});

// A loaded scenario with its cell graph (its map and the cost of every move on it,
// planner::CellGraph): where the CLI's Problems are built. Not movable: hand it around by
// reference or unique_ptr.
class LoadedScenario {
 public:
  explicit LoadedScenario(Scenario scenario);
  LoadedScenario(const LoadedScenario&) = delete;
  LoadedScenario& operator=(const LoadedScenario&) = delete;

  const Scenario& scenario() const { return scenario_; }
  const CostModel& cost_model() const { return graph_.model(); }
  const EdgeCosts& edge_costs() const { return graph_.costs(); }
  planner::Problem problem() const { return graph_.problem(scenario_.start, scenario_.goal); }

 private:
  Scenario scenario_;
  planner::CellGraph graph_;
};

// The paper's world (docs/model.md "Readings", rule C_R): the cells of every threat zone's
// core, those whose centre lies within core_fraction x its radius, become blocked, nearest to
// a centre first, except a cell whose blocking would cut the goal off from the start (a threat
// watching the only pass leaves the pass open; *left_open counts such cells), and the start
// and goal. The zones stay, so the cells around a core still pay the threat cost.
Result<Scenario> paper_world(const Scenario& scenario, double core_fraction = 0.5, int* left_open = nullptr);

// Loads a scenario file; the Error reads "FILE:LINE: what".
Result<std::unique_ptr<LoadedScenario>> load(const std::filesystem::path& file);

// One planner run as reported: the plan, and the metrics of its cells through cell centres.
struct RunResult {
  std::uint64_t seed = 0;
  planner::Plan plan;
  bool has_path = false;
  PathMetrics metrics;          // valid when has_path
  std::vector<Cell> key_nodes;  // valid when has_path
};
RunResult evaluate(const LoadedScenario& s, std::uint64_t seed, planner::Plan plan);

// Runs seeds seed0 .. seed0+runs-1, on up to `workers` threads (each run single-threaded when
// workers > 1, so the cores are not oversubscribed; results do not depend on it). on_done is
// called (from any thread, serialised) after each run with the number finished so far.
std::vector<RunResult> run_many(const PlannerSpec& spec, const LoadedScenario& s, std::uint64_t seed0,
                                int runs, int workers,
                                const std::function<void(int done, const RunResult&)>& on_done = {});

// True when a cost equals the optimum within 1e-9 relative (docs/cli.md).
bool hits_optimum(double cost, double optimum);
// 100 * (cost - optimum) / optimum.
double gap_pct(double cost, double optimum);

// Statistics over runs. Mean, variance and turns are over the runs that found a path;
// variance is the sample variance (n-1), 0 for a single run (docs/cli.md).
struct Summary {
  int runs = 0;
  int with_path = 0;
  std::optional<double> mean;
  std::optional<double> variance;
  int optimum_hits = 0;
  std::optional<double> mean_turns;
  std::optional<double> mean_gap_pct;
  std::optional<double> best;
  std::optional<double> worst;
};
Summary summarize(const std::vector<RunResult>& runs, double optimum_cost);

// Mean over runs of the best-so-far cost after each iteration; +inf at an iteration where some
// run had no path yet (the mean is undefined there).
std::vector<double> mean_convergence(const std::vector<RunResult>& runs);

std::string fixed(double value, int decimals = 2);
std::string fixed(const std::optional<double>& value, int decimals = 2, std::string_view none = "-");

}  // namespace hexnav::cli
