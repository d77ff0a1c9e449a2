// ICACO at scale (docs/mission-planner.md#icaco-at-scale): optimum hits, gap and time on seeded
// random maps the planner was never tuned on (scengen seeds 1001.. at 50x50, 2001.. at 100x100,
// 3001.. at 300x300; the library's random-* use seeds 50, 100, 300), against plan_exact. Every
// time is also given as a ratio to Dijkstra on the 1000x1000 benchmark map measured in the same
// run (load-robust on a shared machine).
//
//   hexnav_bench_planner_scale [--size N] [--maps K] [--kind scengen|cells] [--reps R] [--deadline-ms D] [--no-retain]
//                              [key=value ...]
//
// --kind library:NAME: the library scenario NAME (HEXNAV_SOURCE_DIR/sim/scenarios), seed k as
// "map" k.
// key=value overrides any icaco_params() key of the default preset (e.g. wall_distance=0).
// --first-map F: maps F.. instead of 1.. (fresh seeds). --maps K: maps 1..K of the size, ICACO seed k on map k. --reps R: each run R times, median
// time. --deadline-ms D: every run bounded by a deadline D ms after its start (anytime figures:
// plan_anytime, as a replan runs). --no-retain: without retain_freed_memory() (glibc's default).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../../components/mission_planner/core/test/test_worlds.hpp"
#include "hexnav/common/heap.hpp"
#include "hexnav/common/param_table.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "hexnav/mission_planner/icaco.hpp"
#include "hexnav/mission_planner/replan.hpp"
#include "hexnav/scengen/generator.hpp"

using namespace hexnav;
using namespace hexnav::planner;
using namespace hexnav::planner::testing;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The 1000x1000 map of planner_bench.cpp's BM_Exact/1000 (same generator, same blobs).
std::unique_ptr<World> big_world() {
  MapRng rng(1000);
  Map map(Grid(Layout::hex, 1000, 1000, 1000.0));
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
  return std::make_unique<World>(std::move(map), std::vector<ThreatZone>{zone("a", {3e5, 4e5}, 5e4, 1.0)}, CostWeights{},
                                 Cell{0, 0}, Cell{999, 999});
}

double time_ms(const auto& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double dijkstra_1000_ms() {
  static const auto w = big_world();
  std::vector<double> t;
  // The plain Dijkstra (F only), as BM_Exact/1000: the reference the ratios have always used.
  for (int k = 0; k < 5; ++k) t.push_back(time_ms([&] { (void)plan_exact(w->problem(), {}, ExactObjective::cost_only); }));
  return median(t);
}

// kind "scengen": the scenario generator (blobs of 1.5-4 cells, corridor carved to the goal);
// "cells": test_worlds' random_world, each cell an obstacle with probability 0.25, and n/5 threat
// disks (unreachable draws are skipped: map k is the k-th reachable seed from 1000 k).
std::unique_ptr<World> scale_world(const std::string& kind, int size, int k) {
  if (kind.rfind("library:", 0) == 0) {  // a library scenario; map k = seed k on it
    auto w = scenario_world(kind.substr(8));
    if (!w) {
      std::fprintf(stderr, "no scenario %s under %s\n", kind.c_str(), scenario_dir().string().c_str());
      std::exit(2);
    }
    return w;
  }
  if (kind == "cells") {
    for (std::uint64_t s = 1000ULL * static_cast<std::uint64_t>(k);; ++s) {
      auto w = random_world(Layout::hex, size, size, s, 0.25, size / 5);
      if (w->map.reachable(w->start, w->goal)) return w;
    }
  }
  scengen::GeneratorParams p;
  p.rows = size;
  p.cols = size;
  p.seed = static_cast<std::uint64_t>(size == 50 ? 1000 + k : size == 100 ? 2000 + k : 3000 + k);
  p.obstacle_density = size <= 50 ? 0.20 : 0.25;
  p.threat_count = size <= 50 ? 5 : size <= 100 ? 10 : 25;
  auto s = scengen::generate(p);
  if (!s) {
    std::fprintf(stderr, "generate: %s\n", s.error().to_string().c_str());
    std::exit(2);
  }
  return std::make_unique<World>(s->map, s->threats, s->weights, s->start, s->goal);
}

}  // namespace

int main(int argc, char** argv) {
  int size = 100;
  int maps = 30;
  int first_map = 1;  // maps first_map .. first_map + maps - 1: fresh seeds for tuning
  int reps = 1;
  double deadline_ms = 0.0;
  std::string kind = "scengen";
  bool retain = true;
  IcacoConfig config = IcacoConfig::defaults();
  const auto& table = icaco_params();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--size") {
      size = std::stoi(value());
    } else if (a == "--maps") {
      maps = std::stoi(value());
    } else if (a == "--first-map") {
      first_map = std::stoi(value());
    } else if (a == "--reps") {
      reps = std::stoi(value());
    } else if (a == "--no-retain") {
      retain = false;
    } else if (a == "--kind") {
      kind = value();
    } else if (a == "--deadline-ms") {
      deadline_ms = std::stod(value());
    } else if (const auto eq = a.find('='); eq != std::string::npos) {
      const std::string key = a.substr(0, eq);
      bool found = false;
      for (const auto& p : table.params()) {
        if (p.name == key) {
          p.set(config, std::stod(a.substr(eq + 1)));
          found = true;
        }
      }
      if (!found) {
        std::fprintf(stderr, "unknown icaco key %s\n", key.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (const hexnav::Result<void> ok = config.validate(); !ok.ok()) {
    std::fprintf(stderr, "config: %s\n", ok.error().to_string().c_str());
    return 2;
  }
  // As the planner service and hexnav do (docs/mission-planner.md#icaco-at-scale); --no-retain
  // measures glibc's default (fresh pages for every plan's big tables).
  if (retain) retain_freed_memory();
  const double dijkstra_before = dijkstra_1000_ms();
  const Icaco planner(config);
  int hits = 0;
  int with_path = 0;
  double gap_sum = 0.0;
  double gap_max = 0.0;
  std::vector<double> times;
  std::vector<double> exact_times;
  std::vector<double> cpu_times;  // process CPU time (all threads, spinning included)
  double turns_sum = 0.0;
  double fewest_sum = 0.0;
  for (int k = first_map; k < first_map + maps; ++k) {
    const auto w = scale_world(kind, size, k);
    Plan exact;
    exact_times.push_back(time_ms([&] { exact = plan_exact(w->problem()); }));
    std::vector<double> t;
    std::vector<double> cpu;
    Plan p;
    for (int r = 0; r < reps; ++r) {
      Bounds b;
      b.max_iterations = config.iterations;
      const auto t0 = std::chrono::steady_clock::now();
      if (deadline_ms > 0) b.deadline = t0 + std::chrono::microseconds(static_cast<long long>(deadline_ms * 1000));
      const std::clock_t c0 = std::clock();
      // With a deadline, the anytime replan's run (the exact path when no ant arrived in time).
      p = deadline_ms > 0 ? plan_anytime(planner, w->problem(), b, static_cast<std::uint64_t>(k))
                          : planner.plan(w->problem(), b, static_cast<std::uint64_t>(k));
      t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      cpu.push_back(1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    }
    const double ms = median(t);
    times.push_back(ms);
    cpu_times.push_back(median(cpu));
    if (p.cells.empty()) {
      std::printf("map %2d: no path (%s) %.1f ms\n", k, p.message.c_str(), ms);
      continue;
    }
    ++with_path;
    const int turns = count_turns(w->map.grid(), p.cells);
    const int fewest = exact.optimum_turns.value_or(-1);
    turns_sum += turns;
    fewest_sum += fewest;
    const double gap = 100.0 * (p.cost / exact.cost - 1.0);
    const bool hit = std::abs(p.cost - exact.cost) <= 1e-9 * exact.cost;
    hits += hit ? 1 : 0;
    gap_sum += gap;
    gap_max = std::max(gap_max, gap);
    std::printf("map %2d: F %.4f opt %.4f gap %.3f %% (certified %.3f %%) %s turns %d (fewest at opt %d)  %.1f ms  it %d best_it %d status %s\n", k,
                p.cost, exact.cost, gap, p.gap_pct().value_or(-1.0), hit ? "hit" : "   ", turns, fewest, ms, p.iterations, p.best_iteration,
                std::string(to_string(p.status)).c_str());
    std::fflush(stdout);
  }
  const double dijkstra_after = dijkstra_1000_ms();
  const double dijkstra = median({dijkstra_before, dijkstra_after});
  const double t_med = median(times);
  std::printf(
      "%s%s maps %d: hits %d/%d, mean gap %.3f %%, max gap %.3f %%, median ICACO %.1f ms (= %.3f x Dijkstra "
      "1000x1000 %.1f ms), mean ICACO %.1f ms, median CPU %.1f ms, median exact (fewest turns) on the map %.3f ms, "
      "mean turns %.2f against %.2f fewest at the optimum (%.3f x)\n",
      kind.c_str(), kind.rfind("library:", 0) == 0 ? "" : (" size " + std::to_string(size)).c_str(), maps, hits, maps, with_path > 0 ? gap_sum / with_path : NAN, gap_max, t_med, t_med / dijkstra, dijkstra,
      [&] {
        double s = 0;
        for (double x : times) s += x;
        return s / static_cast<double>(times.size());
      }(),
      median(cpu_times), median(exact_times), with_path > 0 ? turns_sum / with_path : NAN,
      with_path > 0 ? fewest_sum / with_path : NAN, fewest_sum > 0 ? turns_sum / fewest_sum : NAN);
  return 0;
}
