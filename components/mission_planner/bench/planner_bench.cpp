// Planner timings: ICACO (paper and default presets), CACO and Dijkstra on the library
// scenarios (generated maps when the files are absent), Dijkstra at 1000x1000, a 100x100 replan
// with and without the kept cell graph, and how fast a planner stops when cancelled or out of
// time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <vector>
#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "../core/test/test_worlds.hpp"
#include "hexnav/common/heap.hpp"
#include "hexnav/mission_planner/caco.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/mission_planner/planner.hpp"
#include "hexnav/mission_planner/replan.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;

namespace {

// Library scenario by size, or a generated map of the same size.
const World& world(int size) {
  static std::map<int, std::unique_ptr<World>> cache;
  auto& w = cache[size];
  if (!w) {
    const char* name = size == 20 ? "terrain-20" : size == 30 ? "terrain-30" : size == 50 ? "random-50" : "random-100";
    w = scenario_world(name);
    if (!w) w = blob_world(Layout::hex, size, size, 1, size / 4, size / 10);
  }
  return *w;
}

// 1000x1000 open hex grid with obstacle blobs, start and goal in opposite corners.
const World& big_world() {
  static std::unique_ptr<World> w = [] {
    MapRng rng(1000);
    Map map(Grid(Layout::hex, 1000, 1000, 1000.0));
    const Grid& g = map.grid();
    for (int b = 0; b < 400; ++b) {
      const int r0 = rng.below(1000);
      const int c0 = rng.below(1000);
      const int rad = 3 + rng.below(20);
      for (int r = std::max(0, r0 - rad); r <= std::min(999, r0 + rad); ++r) {
        for (int c = std::max(0, c0 - rad); c <= std::min(999, c0 + rad); ++c) {
          if ((r - r0) * (r - r0) + (c - c0) * (c - c0) <= rad * rad && r > 2 && r < 997) map.set_obstacle({r, c});
        }
      }
    }
    (void)g;
    return std::make_unique<World>(std::move(map), std::vector<ThreatZone>{zone("a", {3e5, 4e5}, 5e4, 1.0)},
                                   CostWeights{}, Cell{0, 0}, Cell{999, 999});
  }();
  return *w;
}

// Dijkstra on big_world(), median of 3 after a warm-up run (its first run faults ~20 MB of
// pages in: 94 ms against 65 ms warm on this VM), measured once per run: every ICACO figure is
// also given as a ratio to it ("x_dijkstra1000"), which a loaded machine changes much less than
// the times. It matches BM_Exact/1000.
double dijkstra_1000_ms() {
  static const double ms = [] {
    benchmark::DoNotOptimize(plan_exact(big_world().problem(), {}, ExactObjective::cost_only).cost);
    std::vector<double> t;
    for (int k = 0; k < 3; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(plan_exact(big_world().problem(), {}, ExactObjective::cost_only).cost);
      t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[1];
  }();
  return ms;
}

// Runs plan() under the benchmark loop; counters: the ratio to Dijkstra 1000x1000, the gap to
// the optimum (%) and the iterations run (fewer than 100 when the bounds stop at the optimum).
void icaco_run(benchmark::State& state, const World& w, const IcacoConfig& config, const Bounds& bounds) {
  const Icaco planner(config);
  const double dijkstra = dijkstra_1000_ms();
  double wall_ms = 0.0;
  double gap = -1.0;
  int iterations = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Bounds b = bounds;
    if (bounds.deadline) b.deadline = t0 + (*bounds.deadline - std::chrono::steady_clock::time_point{});
    const Plan p = planner.plan(w.problem(), b, 1);
    wall_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(p.cost);
    gap = p.gap_pct().value_or(-1.0);
    iterations = p.iterations;
  }
  const double per_run = wall_ms / static_cast<double>(state.iterations());
  state.counters["x_dijkstra1000"] = per_run / dijkstra;
  state.counters["dijkstra1000_ms"] = dijkstra;
  state.counters["gap_pct"] = gap;  // -1: no path
  state.counters["iterations"] = iterations;
}

void icaco(benchmark::State& state, IcacoConfig config, Bounds bounds = {}) {
  const World& w = world(static_cast<int>(state.range(0)));
  config.threads = static_cast<int>(state.range(1));
  icaco_run(state, w, config, bounds);
}

// A deadline relative to the start of each run: icaco_run adds it to the run's start.
Bounds relative_deadline(double ms) {
  Bounds b;
  b.deadline = std::chrono::steady_clock::time_point{} +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double, std::milli>(ms));
  return b;
}

void BM_IcacoPaper(benchmark::State& state) { icaco(state, IcacoConfig::paper()); }
void BM_IcacoDefault(benchmark::State& state) { icaco(state, IcacoConfig::defaults()); }
// The default preset running every iteration (no convergence stop): what the stop saves.
void BM_IcacoDefaultEvery(benchmark::State& state) {
  IcacoConfig c = IcacoConfig::defaults();
  c.stop_after_stagnant_iterations = 0;
  icaco(state, c);
}
// The default preset before issue 13 (Euclidean eta, every ant of free/6, the local search
// unbounded in span, no turn preference): the "before" row of the geodesic default.
IcacoConfig euclidean() {
  IcacoConfig c = IcacoConfig::defaults();
  c.wall_distance = false;
  c.prefer_fewer_turns = false;
  c.local_search_span = 10;  // the rule's bound (it had none)
  c.max_ants = 0;
  c.stop_after_stagnant_iterations = 0;  // it ran every iteration
  return c;
}
void BM_IcacoEuclidean(benchmark::State& state) { icaco(state, euclidean()); }
// An anytime replan: 50 ms from the start of the run (or the colony's convergence, if sooner).
void BM_IcacoReplan50ms(benchmark::State& state) { icaco(state, IcacoConfig::defaults(), relative_deadline(50.0)); }
// random-300 (90 000 cells): the default preset's 100 iterations, and the pre-issue-13 default
// for 10 (its 100 take minutes). Skipped when the library is not reachable.
void BM_Icaco300(benchmark::State& state) {
  static std::unique_ptr<World> w = scenario_world("random-300");
  if (!w) {
    state.SkipWithError("random-300 not found (set HEXNAV_SOURCE_DIR)");
    return;
  }
  IcacoConfig c = state.range(0) == 0 ? IcacoConfig::defaults() : euclidean();
  if (state.range(0) == 1) c.iterations = 10;
  icaco_run(state, *w, c, {});
}

void BM_Caco(benchmark::State& state) {
  const World& w = world(static_cast<int>(state.range(0)));
  CacoConfig c;
  c.threads = static_cast<int>(state.range(1));
  const Caco planner(c);
  for (auto _ : state) benchmark::DoNotOptimize(planner.plan(w.problem(), {}, 1).cost);
}

// The plain Dijkstra (F only, ExactObjective::cost_only): BM_Exact/1000 is the reference of
// every ratio, as it was before the exact planner looked for the fewest turns.
void BM_Exact(benchmark::State& state) {
  const World& w = state.range(0) == 1000 ? big_world() : world(static_cast<int>(state.range(0)));
  double cost = 0;
  for (auto _ : state) {
    cost = plan_exact(w.problem(), {}, ExactObjective::cost_only).cost;
    benchmark::DoNotOptimize(cost);
  }
  state.counters["cost"] = cost;
}
// The exact planner as it runs (fewest turns among optimal paths: two Dijkstras and a 0-1
// search over cell x direction).
void BM_ExactFewestTurns(benchmark::State& state) {
  const World& w = state.range(0) == 1000 ? big_world() : world(static_cast<int>(state.range(0)));
  double turns = 0;
  for (auto _ : state) {
    const Plan p = plan_exact(w.problem());
    turns = p.optimum_turns.value_or(-1);
    benchmark::DoNotOptimize(p.cost);
  }
  state.counters["turns"] = turns;
}

// How fast a planner gives up. BM_StopBeforeStart: the cancel flag already set (the figure the
// unit tests used to bound with a wall clock: they now check that no search work was done).
// BM_DeadlineOvershoot: a deadline 5 ms into a search that takes longer; "overshoot_us" is how
// late the planner returns after it (Dijkstra polls every 4096 pops, the colonies per walk).
// Arg 0: Dijkstra on the 1000x1000 map, 1: ICACO (default preset, 2 threads) on 30x30.
void BM_StopBeforeStart(benchmark::State& state) {
  const bool exact = state.range(0) == 0;
  const World& w = exact ? big_world() : world(30);
  const Icaco icaco(IcacoConfig::defaults());
  std::atomic<bool> cancel{true};
  Bounds b;
  b.cancel = &cancel;
  for (auto _ : state) {
    const Plan p = exact ? plan_exact(w.problem(), b) : icaco.plan(w.problem(), b, 1);
    if (p.status != Status::cancelled) state.SkipWithError("not cancelled");
    benchmark::DoNotOptimize(p.status);
  }
}

void BM_DeadlineOvershoot(benchmark::State& state) {
  const bool exact = state.range(0) == 0;
  const World& w = exact ? big_world() : world(30);
  IcacoConfig c = IcacoConfig::defaults();
  c.threads = 2;
  const Icaco icaco(c);
  double overshoot_us = 0.0;
  for (auto _ : state) {
    Bounds b;
    b.max_iterations = 100000;  // the deadline stops it, not the iterations
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(5);
    b.deadline = deadline;
    const Plan p = exact ? plan_exact(w.problem(), b) : icaco.plan(w.problem(), b, 1);
    const auto back = std::chrono::steady_clock::now();
    if (p.status != Status::deadline_exceeded) state.SkipWithError("finished before the deadline");
    overshoot_us += std::chrono::duration<double, std::micro>(back - deadline).count();
  }
  state.counters["overshoot_us"] = overshoot_us / static_cast<double>(state.iterations());
}

// A replan on the 100x100 map (random-100): from a fifth of the way along the exact path with a
// pop-up a third of the way along. Arg 0: the graph built for the replan (the map's move costs
// computed again, as replans did before the planner service kept a mission's graph), 1: on the
// kept graph (replan_around(CellGraph, ...), the planner service's). Arg 1 of the pair: ICACO
// without a deadline (0, so the run ends by convergence, not the clock) or the exact planner (1).
void BM_Replan100(benchmark::State& state) {
  const World& w = world(100);
  static const CellGraph kept(w.map, w.model);
  const Grid& g = w.map.grid();
  const std::vector<Cell> path = plan_exact(w.problem()).cells;
  if (path.size() < 10) {
    state.SkipWithError("no path on the 100x100 map");
    return;
  }
  const Vec2 from = g.center(path[path.size() / 5]);
  const std::vector<Keepout> pops{{g.center(path[path.size() / 3]), 1.5 * g.spacing_m()}};
  const bool keep = state.range(0) == 1;
  const Planner planner = state.range(1) == 0 ? icaco_planner() : exact_planner();
  std::size_t cells = 0;
  for (auto _ : state) {
    const ReplanAnswer a = keep ? replan_around(kept, from, w.goal, pops, 100.0, planner, 7)
                                : replan_around(w.map, w.model, from, w.goal, pops, 100.0, planner, 7);
    cells = a.plan.cells.size();
    benchmark::DoNotOptimize(cells);
  }
  state.counters["cells"] = static_cast<double>(cells);
}
// What a kept graph saves: building the 100x100 map's CellGraph alone.
void BM_CellGraph100(benchmark::State& state) {
  const World& w = world(100);
  for (auto _ : state) {
    const CellGraph graph(w.map, w.model);
    benchmark::DoNotOptimize(graph.costs().min_edge());
  }
}

void sizes_threads(benchmark::internal::Benchmark* b) {
  for (const int size : {20, 30, 50, 100}) {
    for (const int threads : {1, 2}) b->Args({size, threads});
  }
}

}  // namespace

BENCHMARK(BM_IcacoPaper)->Apply(sizes_threads)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_IcacoDefault)->Apply(sizes_threads)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_IcacoDefaultEvery)->Apply(sizes_threads)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_IcacoEuclidean)->Apply(sizes_threads)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_IcacoReplan50ms)->Args({100, 2})->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Icaco300)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true);
BENCHMARK(BM_Caco)->Apply(sizes_threads)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ExactFewestTurns)->Arg(20)->Arg(30)->Arg(50)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_Exact)->Arg(20)->Arg(30)->Arg(50)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK(BM_Replan100)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_CellGraph100)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK(BM_StopBeforeStart)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DeadlineOvershoot)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

int main(int argc, char** argv) {
  // As the planner service and hexnav run (docs/mission-planner.md#icaco-at-scale): freed pages
  // stay for the next plan.
  hexnav::retain_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
