// ThreatField query cost on a paper-sized scenario: 30x30 hex cells of 1 km, ~15 % obstacles,
// 10 pop-ups of 800 m, query points uniform over free space.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "hexnav/common/threat_field.hpp"

namespace {

using namespace hexnav;

// A self-contained LCG (Knuth's MMIX constants) so the scenario never changes with the library.
struct Lcg {
  std::uint64_t state;
  double next01() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * next01(); }
};

struct Scenario {
  Map map{Grid(Layout::hex, 30, 30, 1000.0)};
  std::vector<Vec2> points;  // free-space query points (outside obstacles and pop-ups)
  std::vector<Vec2> headings;

  Scenario() {
    Lcg rng{12345};
    const Grid& g = map.grid();
    for (int i = 0; i < g.cell_count(); ++i) {
      if (rng.next01() < 0.15) map.set_obstacle(g.cell(i));
    }
  }

  void add_popups(ThreatField& field) const {
    Lcg rng{777};
    for (int s = 0; s < 10; ++s) field.set_popup(s, {rng.uniform(2000.0, 27000.0), rng.uniform(2000.0, 23000.0)}, 800.0);
  }

  void make_points(ThreatField& field) {
    Lcg rng{4242};
    const Grid& g = map.grid();
    while (points.size() < 4096) {
      const Vec2 p{rng.uniform(g.min_corner_m().x, g.max_corner_m().x), rng.uniform(g.min_corner_m().y, g.max_corner_m().y)};
      if (field.nearest(p).contact) continue;
      points.push_back(p);
      const double a = rng.uniform(-std::numbers::pi, std::numbers::pi);
      headings.push_back({25.0 * std::cos(a), 25.0 * std::sin(a)});
    }
  }
};

struct Fixture {
  Scenario scenario;
  ThreatField field{scenario.map, 32};
  Fixture() {
    scenario.add_popups(field);
    scenario.make_points(field);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void report(benchmark::State& state, std::uint64_t queries0, std::uint64_t contacts) {
  const Fixture& f = fixture();
  state.counters["fcl_queries/op"] =
      benchmark::Counter(static_cast<double>(f.field.query_count() - queries0), benchmark::Counter::kAvgIterations);
  state.counters["contacts/op"] = benchmark::Counter(static_cast<double>(contacts), benchmark::Counter::kAvgIterations);
}

void BM_NearestPoint(benchmark::State& state, double range_m) {
  Fixture& f = fixture();
  const std::uint64_t q0 = f.field.query_count();
  std::uint64_t contacts = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const Proximity r = f.field.nearest(f.scenario.points[i], range_m);
    benchmark::DoNotOptimize(r);
    contacts += r.contact ? 1 : 0;
    i = (i + 1) % f.scenario.points.size();
  }
  report(state, q0, contacts);
}

void BM_NearestAlong(benchmark::State& state, double range_m) {
  Fixture& f = fixture();
  const std::uint64_t q0 = f.field.query_count();
  std::uint64_t contacts = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec2 a = f.scenario.points[i];
    const Proximity r = f.field.nearest_along(a, a + f.scenario.headings[i], range_m);
    benchmark::DoNotOptimize(r);
    contacts += r.contact ? 1 : 0;
    i = (i + 1) % f.scenario.points.size();
  }
  report(state, q0, contacts);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

BENCHMARK_CAPTURE(BM_NearestPoint, range_inf, kInf);
BENCHMARK_CAPTURE(BM_NearestPoint, range_300m, 300.0);
BENCHMARK_CAPTURE(BM_NearestAlong, seg25m_range_inf, kInf);
BENCHMARK_CAPTURE(BM_NearestAlong, seg25m_range_300m, 300.0);

}  // namespace
