// Fleet benchmarks (docs/flight.md#fleets, docs/executive.md#benchmarks): the 8-vehicle library
// fleet flown offline (wall time, planner time per vehicle, the executives' step times), and
// IDWA's cycle with 0, 4 and 8 other vehicles close by: vehicle 1's flown states replayed through
// Idwa::step with K disks on a ring 400-750 m around it, each closing on it at 30 m/s (all kept by
// select_movers, the worst case), and with the 7 others as they flew. One core, allocations counted;
// the replays time each cycle in thread CPU time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <time.h>

#include "alloc_counter.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/common/threat_field.hpp"
#include "hexnav/executive/idwa.hpp"
#include "hexnav/flight/fleet.hpp"

using namespace hexnav;

namespace {
// This thread's CPU time (us): what a cycle costs without the preemptions of a loaded machine
// (2 cores shared by several builds: wall-clock percentiles there measure the scheduler).
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(HEXNAV_SOURCE_DIR) + "/sim/scenarios/fleet-terrain-30-8.yaml";
  Result<Scenario> loaded = load_scenario(file);
  if (!loaded) {
    std::fprintf(stderr, "%s\n", loaded.error().to_string().c_str());
    return 2;
  }
  const Scenario& sc = *loaded;
  if (!sc.is_fleet()) {
    std::fprintf(stderr, "%s: not a fleet scenario\n", file.c_str());
    return 2;
  }
  const auto cfg = executive::ExecutiveConfig::from_overrides(sc.uav, sc.source);
  if (!cfg) {
    std::fprintf(stderr, "%s\n", cfg.error().to_string().c_str());
    return 2;
  }
  flight::FlightOptions fo;
  fo.exec = *cfg;
  const auto w0 = std::chrono::steady_clock::now();
  const Result<flight::FleetResult> r = flight::fly_fleet(sc, fo, flight::icaco_planner());
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().to_string().c_str());
    return 1;
  }
  double plan_ms = 0.0;
  std::printf("%s: %zu vehicles, %s, mission %.1f s simulated in %.0f ms wall (%.0fx), min separation %.1f m, %d violations\n",
              sc.name.c_str(), r->vehicles.size(), r->all_reached() ? "all reached" : "NOT all reached", r->mission_time_s,
              wall_ms, r->mission_time_s * 1000.0 / wall_ms, r->min_separation_m, r->separation_violations);
  for (const flight::FleetVehicleResult& v : r->vehicles) {
    plan_ms += v.flight.plan_ms;
    std::printf("  vehicle %d: planned in %.1f ms (%d shared cells left), flown %.1f s, step p50 %.1f us p99 %.1f us max %.1f us\n",
                v.id, v.flight.plan_ms, v.shared_cells, v.flight.total_time_s, v.flight.cycle.p50_us, v.flight.cycle.p99_us,
                v.flight.cycle.max_us);
  }
  std::printf("planner: %.1f ms for %zu vehicles, %.1f ms per vehicle (ICACO default preset, sharing rounds included)\n", plan_ms,
              r->vehicles.size(), plan_ms / static_cast<double>(r->vehicles.size()));

  // Replays of vehicle 1's states.
  const flight::FleetVehicleResult& me = r->vehicles.front();
  const Scenario one = vehicle_scenario(sc, 0);
  const double dt = cfg->idwa.control_period_s;
  const auto replay = [&](const char* label, int k_close, bool as_flown) {
    executive::Idwa idwa(cfg->idwa, cfg->limits);
    ThreatField field(one.map, std::max<int>(1, static_cast<int>(one.popups.size())));
    std::vector<bool> on(me.flight.popups.size(), false);
    std::vector<double> us;
    us.reserve(me.flight.samples.size());
    std::vector<executive::MovingDisk> disks(executive::kMaxMovingDisks);
    long rejected = 0;
    std::size_t k = 0;
    const auto allocations = hexnav::test::count_allocations([&] {
      for (const flight::Sample& s : me.flight.samples) {
        for (std::size_t i = 0; i < me.flight.popups.size(); ++i) {
          const double at = me.flight.popups[i].appeared_s;
          if (!on[i] && at >= 0 && at <= s.t_s) {
            field.set_popup(static_cast<int>(i), one.popups[i].center_m, one.popups[i].radius_m);
            on[i] = true;
          }
        }
        int n = 0;
        if (as_flown) {
          // The others' states at the same mission time (vehicle 1 launched at 0).
          for (std::size_t j = 1; j < r->vehicles.size(); ++j) {
            const flight::FleetVehicleResult& o = r->vehicles[j];
            const long idx = static_cast<long>(k) - std::lround(o.launch_s / dt);
            if (idx < 0 || idx >= static_cast<long>(o.flight.samples.size())) continue;
            const VehicleState& os = o.flight.samples[static_cast<std::size_t>(idx)].state;
            disks[static_cast<std::size_t>(n++)] = {os.position_m, Vec2{std::cos(os.heading_rad), std::sin(os.heading_rad)} * os.v_mps,
                                                    sc.separation_m};
          }
        } else {
          for (int j = 0; j < k_close; ++j) {
            const double a = s.state.heading_rad + 2.0 * std::numbers::pi * j / k_close + 0.3;
            const Vec2 dir{std::cos(a), std::sin(a)};
            disks[static_cast<std::size_t>(n++)] = {s.state.position_m + dir * (400.0 + 50.0 * j), dir * -30.0, sc.separation_m};
          }
        }
        idwa.set_moving_disks({disks.data(), static_cast<std::size_t>(n)});
        const std::size_t ahead = std::min(me.flight.samples.size() - 1, k + 200);
        const double t0 = thread_cpu_us();
        const executive::IdwaDecision& d = idwa.step(s.state, me.flight.samples[ahead].state.position_m, field);
        us.push_back(thread_cpu_us() - t0);
        rejected += d.stats.rejected_separation;
        ++k;
      }
    });
    const flight::CycleStats st = flight::cycle_stats(us, dt);
    std::printf("IDWA %-22s %ld cycles (thread CPU time): p50 %7.1f us  p99 %7.1f us  max %7.1f us  mean %7.1f us  separation rejections/cycle %6.1f  "
                "allocations/cycle %.3f\n",
                label, st.cycles, st.p50_us, st.p99_us, st.max_us, st.mean_us,
                static_cast<double>(rejected) / static_cast<double>(st.cycles),
                static_cast<double>(allocations.total()) / static_cast<double>(st.cycles));
  };
  replay("0 others", 0, false);
  replay("4 others within 600 m", 4, false);
  replay("8 others within 750 m", 8, false);
  replay("7 others as flown", 0, true);
  return 0;
}
