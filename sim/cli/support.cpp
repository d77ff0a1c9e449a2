#include "support.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <system_error>
#include <thread>

#include <fmt/format.h>

namespace hexnav::cli {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace


bool stderr_is_tty() { return ::isatty(STDERR_FILENO) == 1; }

ProgressLine::ProgressLine(bool enabled) : enabled_(enabled) {}

ProgressLine::~ProgressLine() { clear(); }

void ProgressLine::update(std::string_view text, bool force) {
  if (!enabled_) return;
  const std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!force && shown_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  shown_ = true;
  // \r + erase-to-end-of-line: one line that rewrites itself.
  std::fprintf(stderr, "\r\033[K%.*s", static_cast<int>(text.size()), text.data());
  std::fflush(stderr);
}

void ProgressLine::clear() {
  if (!enabled_) return;
  const std::lock_guard lock(mutex_);
  if (!shown_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  shown_ = false;
}


std::string_view to_string(Algo algo) {
  switch (algo) {
    case Algo::icaco: return "icaco";
    case Algo::caco: return "caco";
    case Algo::exact: return "exact";
  }
  return "?";
}

std::string_view to_string(Preset preset) { return preset == Preset::paper ? "paper" : "default"; }

std::optional<Algo> algo_from_string(std::string_view name) {
  if (name == "icaco") return Algo::icaco;
  if (name == "caco") return Algo::caco;
  if (name == "exact") return Algo::exact;
  return std::nullopt;
}

std::optional<Preset> preset_from_string(std::string_view name) {
  if (name == "default") return Preset::defaults;
  if (name == "paper") return Preset::paper;
  return std::nullopt;
}

LoadedScenario::LoadedScenario(Scenario scenario)
    : scenario_(std::move(scenario)), graph_(scenario_.map, scenario_.cost_model()) {}

Result<std::unique_ptr<LoadedScenario>> load(const std::filesystem::path& file) {
  Result<Scenario> s = load_scenario(file);
  if (!s) return s.error();
  return std::make_unique<LoadedScenario>(std::move(s).value());
}

Result<Scenario> paper_world(const Scenario& scenario, double core_fraction, int* left_open) {
  Scenario out = scenario;
  const Grid& grid = out.map.grid();
  // Core cells, nearest to their zone's centre (relative to its radius) first.
  std::vector<std::pair<double, int>> core;
  for (int i = 0; i < grid.cell_count(); ++i) {
    const Cell c = grid.cell(i);
    if (c == out.start || c == out.goal || !out.map.is_free(c)) continue;
    double nearest = kInfinity;
    for (const ThreatZone& z : out.threats) {
      if (z.radius_m > 0) nearest = std::min(nearest, distance(grid.center(c), z.center_m) / z.radius_m);
    }
    if (nearest <= core_fraction) core.emplace_back(nearest, i);
  }
  std::sort(core.begin(), core.end());
  int open = 0;
  for (const auto& [ratio, i] : core) {
    const Cell c = grid.cell(i);
    out.map.set_obstacle(c);
    bool ok = out.map.reachable(out.start, out.goal);
    for (const FleetVehicle& v : out.vehicles) ok = ok && out.map.reachable(v.start, v.goal);
    if (!ok) {
      out.map.set_obstacle(c, false);
      ++open;
    }
  }
  for (const FleetVehicle& v : out.vehicles) {
    if (!out.map.is_free(v.start) || !out.map.is_free(v.goal)) {
      return Error{out.source, "paper world: a vehicle's start or goal lies in a threat core"};
    }
  }
  if (left_open != nullptr) *left_open = open;
  out.name = scenario.name + "-paper-world";
  return out;
}

RunResult evaluate(const LoadedScenario& s, std::uint64_t seed, planner::Plan plan) {
  RunResult r;
  r.seed = seed;
  r.has_path = !plan.cells.empty();
  if (r.has_path) {
    r.metrics = path_metrics(s.scenario().map, s.cost_model(), plan.cells);
    r.key_nodes = key_nodes(s.scenario().map.grid(), plan.cells);
  }
  r.plan = std::move(plan);
  return r;
}

std::vector<RunResult> run_many(const PlannerSpec& spec, const LoadedScenario& s, std::uint64_t seed0,
                                int runs, int workers,
                                const std::function<void(int, const RunResult&)>& on_done) {
  std::vector<RunResult> results(static_cast<std::size_t>(runs));
  PlannerSpec per_run = spec;
  workers = std::clamp(workers, 1, std::max(1, runs));
  if (workers > 1 && per_run.threads == 0) per_run.threads = 1;
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex report;
  const planner::Problem problem = s.problem();
  const auto work = [&] {
    for (int k = next++; k < runs; k = next++) {
      const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(k);
      results[static_cast<std::size_t>(k)] = evaluate(s, seed, run_planner(per_run, problem, seed));
      const int d = ++done;
      if (on_done) {
        const std::lock_guard lock(report);
        on_done(d, results[static_cast<std::size_t>(k)]);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return results;
}

bool hits_optimum(double cost, double optimum) {
  if (!std::isfinite(cost) || !std::isfinite(optimum)) return false;
  return std::abs(cost - optimum) <= 1e-9 * std::max(1.0, std::abs(optimum));
}

double gap_pct(double cost, double optimum) {
  if (optimum == 0.0) return cost == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  return 100.0 * (cost - optimum) / optimum;
}

Summary summarize(const std::vector<RunResult>& runs, double optimum_cost) {
  Summary s;
  s.runs = static_cast<int>(runs.size());
  double sum = 0.0;
  double turns = 0.0;
  double gap = 0.0;
  for (const RunResult& r : runs) {
    if (!r.has_path) continue;
    const double c = r.metrics.cost.cost;
    ++s.with_path;
    sum += c;
    turns += r.metrics.turns;
    gap += gap_pct(c, optimum_cost);
    if (hits_optimum(c, optimum_cost)) ++s.optimum_hits;
    s.best = s.best ? std::min(*s.best, c) : c;
    s.worst = s.worst ? std::max(*s.worst, c) : c;
  }
  if (s.with_path == 0) return s;
  const double n = s.with_path;
  s.mean = sum / n;
  s.mean_turns = turns / n;
  s.mean_gap_pct = gap / n;
  double sq = 0.0;
  for (const RunResult& r : runs) {
    if (r.has_path) sq += (r.metrics.cost.cost - *s.mean) * (r.metrics.cost.cost - *s.mean);
  }
  s.variance = s.with_path > 1 ? sq / (n - 1.0) : 0.0;
  return s;
}

std::vector<double> mean_convergence(const std::vector<RunResult>& runs) {
  std::size_t len = 0;
  for (const RunResult& r : runs) len = std::max(len, r.plan.convergence.size());
  std::vector<double> mean(len, 0.0);
  for (std::size_t i = 0; i < len; ++i) {
    double sum = 0.0;
    for (const RunResult& r : runs) {
      // A run that stopped early keeps its last value (best-so-far does not change after).
      const auto& c = r.plan.convergence;
      const double v = c.empty() ? std::numeric_limits<double>::infinity() : c[std::min(i, c.size() - 1)];
      sum += v;
    }
    mean[i] = runs.empty() ? std::numeric_limits<double>::infinity() : sum / static_cast<double>(runs.size());
  }
  return mean;
}

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:.{}f}", value, decimals);
}

std::string fixed(const std::optional<double>& value, int decimals, std::string_view none) {
  return value ? fixed(*value, decimals) : std::string(none);
}

}  // namespace hexnav::cli
