#pragma once

// What the experiments of `hexnav experiment` share (docs/experiments.md): the options, the
// Context that computes scenarios, exact optima and runs once per process, and small helpers.
// experiment_grid.cpp holds Experiment 1 (grid) and Fig. 6 (params); experiment_command.cpp
// Table 3, convergence, Table 4 and the command itself.

#include <cassert>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/viz/svg.hpp"
#include "report.hpp"
#include "support.hpp"

#ifndef HEXNAV_SCENARIO_DIR
#define HEXNAV_SCENARIO_DIR "sim/scenarios"
#endif

namespace hexnav::cli::experiments {


constexpr double kInf = std::numeric_limits<double>::infinity();

struct ExperimentOptions {
  std::string name;
  std::string out = "out/experiments";
  int runs = 30;
  std::uint64_t seed = 1;
  std::string scenarios;  // empty: ./sim/scenarios if present, else the source tree's
  int jobs = 0;           // 0: all cores
};

inline std::string spec_key(const PlannerSpec& s) {
  const auto opt = [](const std::optional<double>& v) { return v ? viz::format_number(*v, 6) : std::string("-"); };
  return std::string(to_string(s.algo)) + "/" + std::string(to_string(s.preset)) + "/" + opt(s.alpha) + "/" +
         opt(s.beta) + "/" + opt(s.rho) + "/" + (s.ants ? std::to_string(*s.ants) : "-") + "/" +
         std::to_string(s.iterations) + "/" + s.reading + "/" + opt(s.phi) + "/" + opt(s.psi) + "/" +
         opt(s.sigma_per_distance);
}

// Scenarios, exact optima and runs, each computed once per process: `all` shares the runs of
// table3 and convergence (same settings, same seeds).
class Context {
 public:
  explicit Context(const ExperimentOptions& o) : o_(o) {
    if (!o.scenarios.empty()) {
      dir_ = o.scenarios;
    } else if (std::filesystem::is_directory("sim/scenarios")) {
      dir_ = "sim/scenarios";
    } else if (std::filesystem::is_directory(HEXNAV_SCENARIO_DIR)) {
      dir_ = HEXNAV_SCENARIO_DIR;
    } else {
      // Installed (the Debian package): PREFIX/bin/hexnav, the library in PREFIX/share/hexnav/scenarios.
      std::error_code ec;
      const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
      dir_ = ec ? std::filesystem::path(HEXNAV_SCENARIO_DIR) : self.parent_path().parent_path() / "share/hexnav/scenarios";
    }
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    workers_ = o.jobs > 0 ? o.jobs : static_cast<int>(hw);
  }

  const ExperimentOptions& options() const { return o_; }
  const std::filesystem::path& scenario_dir() const { return dir_; }
  const std::filesystem::path& out_dir() const { return out_; }
  int workers() const { return workers_; }
  ProgressLine& progress() { return progress_; }

  // The library's scenario NAME (or one put_scenario() made), loaded once: an Error at the file
  // and line when it does not load (hexnav experiment reports it, exit 2).
  Result<const LoadedScenario*> scenario(const std::string& name) {
    auto it = scenarios_.find(name);
    if (it != scenarios_.end()) return it->second.get();
    auto s = load(dir_ / (name + ".yaml"));
    if (!s) return s.error();
    return scenarios_.emplace(name, std::move(s).value()).first->second.get();
  }

  // The exact optimum of scenario NAME, computed once: an Error when it does not load or has no path.
  Result<const RunResult*> optimum(const std::string& name) {
    auto it = optima_.find(name);
    if (it != optima_.end()) return &it->second;
    const Result<const LoadedScenario*> s = scenario(name);
    if (!s) return s.error();
    planner::Plan p = planner::plan_exact((*s)->problem(), {});
    if (p.cells.empty()) return Error{name, "the exact planner found no path: " + p.message};
    return &optima_.emplace(name, evaluate(**s, 0, std::move(p))).first->second;
  }

  bool has_scenario(const std::string& name) const { return scenarios_.count(name) > 0; }
  // A scenario made in memory (a paper-world map, a generated one) under a name of its own.
  const LoadedScenario& put_scenario(const std::string& name, Scenario s) {
    auto it = scenarios_.find(name);
    if (it != scenarios_.end()) return *it->second;
    return *scenarios_.emplace(name, std::make_unique<LoadedScenario>(std::move(s))).first->second;
  }

  const std::vector<RunResult>& runs(const std::string& name, const PlannerSpec& spec, const std::string& label) {
    return runs_n(name, spec, o_.runs, label);
  }

  // Seeds seed .. seed + n - 1 (the first n of runs()'s). Of a scenario scenario() or optimum()
  // has loaded already (every experiment asks for the optimum first).
  const std::vector<RunResult>& runs_n(const std::string& name, const PlannerSpec& spec, int n, const std::string& label) {
    const std::string key = name + "|" + spec_key(spec) + "|" + std::to_string(n);
    auto it = runs_.find(key);
    if (it != runs_.end()) return it->second;
    const auto loaded = scenarios_.find(name);
    assert(loaded != scenarios_.end());
    const LoadedScenario& s = *loaded->second;
    progress_.update(label + ": run 0/" + std::to_string(n), true);
    auto results = run_many(spec, s, o_.seed, n, workers_, [&](int done, const RunResult&) {
      progress_.update(label + ": run " + std::to_string(done) + "/" + std::to_string(n), done == n);
    });
    return runs_.emplace(key, std::move(results)).first->second;
  }

  // FILE in the output directory: an Error naming it when it cannot be written.
  Result<void> write(const std::string& file, const std::string& content) {
    const auto w = write_file_atomic(out_ / file, content);
    if (!w) return w.error();
    return {};
  }

  void set_out(std::filesystem::path p) { out_ = std::move(p); }

 private:
  ExperimentOptions o_;
  std::filesystem::path dir_;
  std::filesystem::path out_;
  int workers_ = 1;
  ProgressLine progress_;
  std::map<std::string, std::unique_ptr<LoadedScenario>> scenarios_;
  std::map<std::string, RunResult> optima_;
  std::map<std::string, std::vector<RunResult>> runs_;
};

inline PlannerSpec caco_spec() {
  PlannerSpec s;
  s.algo = Algo::caco;
  s.preset = Preset::paper;
  return s;
}

inline PlannerSpec icaco_spec(Preset preset) {
  PlannerSpec s;
  s.algo = Algo::icaco;
  s.preset = preset;
  return s;
}

// The paper preset with one named reading of the paper (planner::icaco_readings, caco_readings).
inline PlannerSpec reading_spec(Algo algo, std::string_view reading) {
  PlannerSpec s;
  s.algo = algo;
  s.preset = Preset::paper;
  s.reading = std::string(reading);
  return s;
}

// A spec's runs on one map: the summary against the optimum, failed walks, mean runtime.
struct Stats {
  Summary sum;
  double failed_walk_pct = 0.0;
  double runtime_ms = 0.0;
};

inline Stats stats_of(const std::vector<RunResult>& runs, double optimum) {
  Stats s;
  s.sum = summarize(runs, optimum);
  long long walks = 0;
  long long failed = 0;
  for (const RunResult& r : runs) {
    walks += r.plan.walks;
    failed += r.plan.failed_walks;
    s.runtime_ms += r.plan.runtime_ms;
  }
  s.failed_walk_pct = walks > 0 ? 100.0 * static_cast<double>(failed) / static_cast<double>(walks) : 0.0;
  if (!runs.empty()) s.runtime_ms /= static_cast<double>(runs.size());
  return s;
}

inline std::string algo_label(const PlannerSpec& s) {
  if (!s.reading.empty()) return (s.algo == Algo::icaco ? "ICACO " : "CACO ") + s.reading;
  if (s.algo == Algo::icaco) return s.preset == Preset::paper ? "ICACO (paper preset)" : "ICACO (default preset)";
  return algo_title(s.algo);
}

inline const RunResult* run_with_seed(const std::vector<RunResult>& runs, std::uint64_t seed) {
  for (const RunResult& r : runs) {
    if (r.seed == seed) return &r;
  }
  return nullptr;
}

// 1-based iteration at which a curve first equals its last value (within 1e-9 relative).
inline int first_reaching_final(const std::vector<double>& curve) {
  if (curve.empty() || !std::isfinite(curve.back())) return 0;
  for (std::size_t i = 0; i < curve.size(); ++i) {
    if (hits_optimum(curve[i], curve.back())) return static_cast<int>(i) + 1;
  }
  return static_cast<int>(curve.size());
}

inline std::string settings_line(const Context& ctx) {
  const auto& o = ctx.options();
  return std::to_string(o.runs) + " runs per setting, seeds " + std::to_string(o.seed) + ".." +
         std::to_string(o.seed + static_cast<std::uint64_t>(o.runs) - 1) + ".";
}

inline std::string command_line(const Context& ctx, const std::string& name) {
  const auto& o = ctx.options();
  return "`hexnav experiment " + name + " --runs " + std::to_string(o.runs) + " --seed " + std::to_string(o.seed) + "`";
}

// Each experiment answers its markdown, or the Error that stopped it (a scenario of the library
// that does not load, a file it cannot write).
// Experiment 1 / Fig. 5 (grid) and Fig. 6 / Table 1 (params): experiment_grid.cpp.
Result<std::string> experiment_grid(Context& ctx);
Result<std::string> experiment_params(Context& ctx);
// The readings study (Table 3 per reading, Fig. 6's ranges, the verdicts): experiment_readings.cpp.
Result<std::string> experiment_readings(Context& ctx);
// The readings' paper-terms claim over 20 qualifying maps per size: experiment_readings.cpp.
Result<std::string> experiment_paper_terms(Context& ctx);
// Sweeps of phi, psi, sigma and the ant count, and 50 x 50 with 355 ants: experiment_sweeps.cpp.
Result<std::string> experiment_sweeps(Context& ctx);

}  // namespace hexnav::cli::experiments
