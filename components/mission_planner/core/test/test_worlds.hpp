#pragma once

// Maps built in code for the planner tests (and the benchmarks): random hex / square8 maps
// with obstacle blobs and threat zones, and the scenario library when it is reachable.

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/mission_planner/plan.hpp"

namespace hexnav::planner::testing {

// A map with its cost model and edge costs; heap-allocated so Problem's pointers stay valid.
struct World {
  World(Map m, std::vector<ThreatZone> zones, CostWeights weights, Cell s, Cell g)
      : map(std::move(m)), model(std::move(zones), weights), costs(map, model), start(s), goal(g) {}

  Map map;
  CostModel model;
  EdgeCosts costs;
  Cell start;
  Cell goal;

  Problem problem() const { return Problem{&map, &costs, start, goal}; }
};

// Tiny deterministic generator for building maps (not the planners' RNG).
class MapRng {
 public:
  explicit MapRng(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ULL + 1) {}
  std::uint64_t next() {
    s_ ^= s_ << 13;
    s_ ^= s_ >> 7;
    s_ ^= s_ << 17;
    return s_;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  int below(int n) { return static_cast<int>(uniform() * n); }

 private:
  std::uint64_t s_;
};

inline ThreatZone zone(std::string name, Vec2 c, double r, double cost_per_km) {
  ThreatZone z;
  z.name = std::move(name);
  z.center_m = c;
  z.radius_m = r;
  z.cost_per_km = UncertainDistribution::constant(cost_per_km);
  return z;
}

// rows x cols, start (0, 0), goal (rows-1, cols-1); each other cell an obstacle with
// probability obstacle_p; `threats` disks at random places. Start and goal stay free;
// reachability is not forced (tests check what they need).
inline std::unique_ptr<World> random_world(Layout layout, int rows, int cols, std::uint64_t seed,
                                           double obstacle_p, int threats, double spacing_m = 1000.0) {
  MapRng rng(seed);
  Map map(Grid(layout, rows, cols, spacing_m));
  const Cell start{0, 0};
  const Cell goal{rows - 1, cols - 1};
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const Cell cell{r, c};
      if (cell == start || cell == goal) continue;
      if (rng.uniform() < obstacle_p) map.set_obstacle(cell);
    }
  }
  std::vector<ThreatZone> zones;
  const Vec2 hi = map.grid().max_corner_m();
  for (int t = 0; t < threats; ++t) {
    zones.push_back(zone("t" + std::to_string(t), {rng.uniform() * hi.x, rng.uniform() * hi.y},
                         spacing_m * (0.8 + 2.0 * rng.uniform()), 0.5 + 3.0 * rng.uniform()));
  }
  return std::make_unique<World>(std::move(map), std::move(zones), CostWeights{}, start, goal);
}

// Obstacle blobs (discs of cells) on an open grid, plus threat zones: paper-like terrain.
inline std::unique_ptr<World> blob_world(Layout layout, int rows, int cols, std::uint64_t seed, int blobs,
                                         int threats, double spacing_m = 1000.0) {
  MapRng rng(seed);
  Map map(Grid(layout, rows, cols, spacing_m));
  const Cell start{1, 1};
  const Cell goal{rows - 2, cols - 2};
  const Grid& g = map.grid();
  for (int b = 0; b < blobs; ++b) {
    const Vec2 c = g.center({rng.below(rows), rng.below(cols)});
    const double r = spacing_m * (0.6 + 0.08 * rows * rng.uniform());
    for (int i = 0; i < g.cell_count(); ++i) {
      const Cell cell = g.cell(i);
      if (cell != start && cell != goal && distance(g.center(cell), c) <= r) map.set_obstacle(cell);
    }
  }
  std::vector<ThreatZone> zones;
  const Vec2 hi = g.max_corner_m();
  for (int t = 0; t < threats; ++t) {
    zones.push_back(zone("t" + std::to_string(t), {rng.uniform() * hi.x, rng.uniform() * hi.y},
                         spacing_m * (1.0 + 0.1 * rows * rng.uniform()), 0.5 + 2.0 * rng.uniform()));
  }
  return std::make_unique<World>(std::move(map), std::move(zones), CostWeights{}, start, goal);
}

// A U-shaped wall opening towards the start on the start-goal line, and two threat zones:
// the paper's "U-trap" idea, built in code.
inline std::unique_ptr<World> u_trap_world(int n = 20) {
  Map map(Grid(Layout::hex, n, n, 1000.0));
  const int lo = n / 4;
  const int hi = 3 * n / 4;
  for (int k = lo; k <= hi; ++k) {
    map.set_obstacle({hi, k});  // top of the U
    map.set_obstacle({k, hi});  // right side
  }
  for (int k = lo + 2; k <= hi; ++k) map.set_obstacle({k, lo + 2});
  for (int k = lo + 2; k <= hi; ++k) map.set_obstacle({lo + 2, k});
  std::vector<ThreatZone> zones{zone("radar", {0.3 * n * 1000.0, 0.75 * n * 866.0}, 2500.0, 1.5),
                                zone("jam", {0.8 * n * 1000.0, 0.3 * n * 866.0}, 2000.0, 2.0)};
  return std::make_unique<World>(std::move(map), std::move(zones), CostWeights{}, Cell{1, 1}, Cell{n - 2, n - 2});
}

// A library scenario (sim/scenarios/NAME.yaml under HEXNAV_SOURCE_DIR or the working
// directory), or nullptr when the file is not there.
inline std::filesystem::path scenario_dir() {
  std::filesystem::path root = ".";
  if (const char* src = std::getenv("HEXNAV_SOURCE_DIR")) root = src;
  return root / "sim" / "scenarios";
}

inline std::unique_ptr<World> scenario_world(const std::string& name) {
  const auto file = scenario_dir() / (name + ".yaml");
  if (!std::filesystem::exists(file)) return nullptr;
  auto loaded = load_scenario(file);
  if (!loaded) return nullptr;
  Scenario& s = loaded.value();
  return std::make_unique<World>(s.map, s.threats, s.weights, s.start, s.goal);
}

}  // namespace hexnav::planner::testing
