// IDWA cycle time on the 30x30 terrain map with 10 pop-ups (docs/executive.md#benchmarks):
// the states of a real closed-loop flight are replayed through Idwa::step in both clearance
// modes, one core, and the executive's own steady-state cycle is timed inside the flight.
// Prints p50 / p99 / max, FCL queries and heap allocations per cycle, and the flight's wall time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/executive/idwa.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/scengen/popups.hpp"

using namespace hexnav;

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(HEXNAV_SOURCE_DIR) + "/sim/scenarios/terrain-30.yaml";
  const int popups = argc > 2 ? std::atoi(argv[2]) : 10;
  Result<Scenario> loaded = load_scenario(file);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().to_string().c_str());
    return 2;
  }
  Scenario sc = *loaded;
  const auto exec_cfg = executive::ExecutiveConfig::from_overrides(sc.uav, sc.source);
  if (!exec_cfg) {
    std::fprintf(stderr, "%s\n", exec_cfg.error().to_string().c_str());
    return 2;
  }
  // POPUPS pop-ups across the exact optimum path (place_popups, seed 7, 1 spacing apart so that
  // ten fit on a 30x30 map).
  const flight::Plan opt = flight::exact_planner()(sc.map, sc.cost_model(), sc.start, sc.goal, 1);
  scengen::PopupPlacement place;
  place.count = popups;
  place.min_separation_frac = 1.0;
  auto pops = scengen::place_popups(sc, opt.cells, place, 7);
  if (!pops) {
    std::fprintf(stderr, "placing %d pop-ups: %s\n", popups, pops.error().to_string().c_str());
    return 2;
  }
  sc.popups = *pops;
  // HEXNAV_BENCH_SCENARIO=FILE writes the scenario flown, for `hexnav fly` to look at.
  if (const char* dump = std::getenv("HEXNAV_BENCH_SCENARIO")) {
    sc.name += "-bench";
    std::FILE* f = std::fopen(dump, "w");
    if (f != nullptr) {
      std::fputs(to_yaml(sc).c_str(), f);
      std::fclose(f);
    }
  }

  flight::FlightOptions fo;
  fo.exec = *exec_cfg;
  const auto w0 = std::chrono::steady_clock::now();
  const Result<flight::FlightResult> r = flight::fly(sc, fo, flight::icaco_planner());
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().to_string().c_str());
    return 1;
  }
  std::printf("scenario %s + %d pop-ups: %s, %.1f s simulated, %d violations, %d replans\n", sc.name.c_str(), popups,
              r->reached ? "reached" : "not reached", r->total_time_s, r->violations, r->replans);
  for (const flight::ReplanEvent& e : r->replan_events) {
    std::printf("  replan at %.1f s (%s) from %s: %s\n", e.t_s, executive::to_string(e.reason),
                e.from ? to_string(*e.from).c_str() : "off the free cells", e.ok ? "new path" : e.message.c_str());
  }
  if (!r->reached) std::printf("  end: %s\n", r->end_reason.c_str());
  std::printf("hexnav fly wall time: %.0f ms (%.0fx real time; planning %.1f ms)\n", wall_ms,
              r->total_time_s * 1000.0 / wall_ms, r->plan_ms);
  std::printf("executive step inside the flight: %ld cycles, p50 %.1f us, p99 %.1f us, max %.1f us\n", r->cycle.cycles,
              r->cycle.p50_us, r->cycle.p99_us, r->cycle.max_us);

  // Replay the flown states through IDWA alone, pop-ups active from the time they appeared.
  for (executive::ClearanceMode mode : {executive::ClearanceMode::swept, executive::ClearanceMode::per_point}) {
    executive::IdwaConfig cfg = exec_cfg->idwa;
    cfg.clearance_mode = mode;
    executive::Idwa idwa(cfg, exec_cfg->limits);
    ThreatField field(sc.map, popups);
    std::vector<double> us;
    us.reserve(r->samples.size());
    std::vector<bool> on(r->popups.size(), false);
    long queries = 0;
    std::size_t k = 0;
    const auto allocations = hexnav::test::count_allocations([&] {
      for (const flight::Sample& s : r->samples) {
        for (std::size_t i = 0; i < r->popups.size(); ++i) {
          if (!on[i] && r->popups[i].appeared_s >= 0 && r->popups[i].appeared_s <= s.t_s) {
            field.set_popup(static_cast<int>(i), sc.popups[i].center_m, sc.popups[i].radius_m);
            on[i] = true;
          }
        }
        // The local goal: where the flight was 20 s later (a key node ahead, roughly).
        const std::size_t ahead = std::min(r->samples.size() - 1, k + 200);
        const Vec2 goal = r->samples[ahead].state.position_m;
        const auto t0 = std::chrono::steady_clock::now();
        const executive::IdwaDecision& d = idwa.step(s.state, goal, field);
        us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        queries += d.stats.queries;
        ++k;
      }
    });
    const flight::CycleStats st = flight::cycle_stats(us, cfg.control_period_s);
    std::printf("IDWA %-9s %ld cycles: p50 %7.1f us  p99 %7.1f us  max %7.1f us  mean %7.1f us  FCL queries/cycle %6.1f  "
                "allocations/cycle %.3f (operator new and malloc)\n",
                executive::to_string(mode), st.cycles, st.p50_us, st.p99_us, st.max_us, st.mean_us,
                static_cast<double>(queries) / static_cast<double>(st.cycles),
                static_cast<double>(allocations.total()) / static_cast<double>(st.cycles));
  }
  return 0;
}
