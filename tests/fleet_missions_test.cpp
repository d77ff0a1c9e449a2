// Fleets flown offline (issue "Fleet"): the library's fleets and a seeded random campaign of
// fleets reach their goals with 0 separation, obstacle or pop-up violations, within the vehicle
// limits (docs/flight.md#fleets).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "flight_checks.hpp"
#include "hexnav/common/rng.hpp"
#include "hexnav/flight/fleet.hpp"
#include "hexnav/flight/flight.hpp"
#include "library.hpp"

using namespace hexnav;
using namespace hexnav::flight;

namespace {

using hexnav::test::options_for;

// What every fleet flight must show, checked from the records: each vehicle's own flight checks,
// and the separation re-measured from the trajectories (every pair at every common sample).
void check_fleet(const Scenario& s, const FleetResult& r, const FlightOptions& o) {
  REQUIRE(r.vehicles.size() == s.vehicles.size());
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    const FleetVehicleResult& v = r.vehicles[i];
    INFO("vehicle " << v.id << ": " << v.flight.end_reason);
    CHECK(v.id == s.vehicles[i].id);
    CHECK(v.flight.violations == 0);
    CHECK(v.flight.vehicle_clamps == 0);
    hexnav::test::check_flight_end(v.flight, vehicle_scenario(s, i), o.exec);
    hexnav::test::check_flight_limits(v.flight, o.exec.idwa.control_period_s);
  }
  // The truth's minimum is no larger than what the samples show (it measures between samples too).
  const double dt = o.exec.idwa.control_period_s;
  double sampled = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    for (std::size_t j = i + 1; j < r.vehicles.size(); ++j) {
      const auto& a = r.vehicles[i];
      const auto& b = r.vehicles[j];
      // Sample k of a vehicle is at mission time launch_tick * dt + k * dt.
      const long la = std::lround(std::ceil(a.launch_s / dt - 1e-9));
      const long lb = std::lround(std::ceil(b.launch_s / dt - 1e-9));
      // Both in the sky: up to the last sample of the one that left first, except its final
      // (arrival) sample, after which it is gone.
      for (long k = std::max(la, lb) + 1;; ++k) {
        const long ka = k - la, kb = k - lb;
        if (ka >= static_cast<long>(a.flight.samples.size()) || kb >= static_cast<long>(b.flight.samples.size())) break;
        sampled = std::min(sampled, distance(a.flight.samples[static_cast<std::size_t>(ka)].state.position_m,
                                             b.flight.samples[static_cast<std::size_t>(kb)].state.position_m));
      }
    }
  }
  CHECK(r.min_separation_m <= sampled + 1e-6);
  CHECK(sampled >= s.separation_m);
}

FleetResult fly_ok(const Scenario& s, const Planner& planner, std::uint64_t seed = 1) {
  FlightOptions o = options_for(s);
  o.seed = seed;
  Result<FleetResult> r = fly_fleet(s, o, planner);
  if (!r) FAIL(r.error().to_string());
  INFO(fleet_text(s, *r));
  check_fleet(s, *r, o);
  return std::move(r).value();
}

}  // namespace

TEST_CASE("Two vehicles head-on through one corridor pass each other keeping the separation", "[fleet]") {
  const Scenario s = hexnav::test::load("fleet-corridor-2");
  const FleetResult r = fly_ok(s, icaco_planner());
  INFO(fleet_text(s, r));
  CHECK(r.all_reached());
  CHECK(r.separation_violations == 0);
  CHECK(r.min_separation_m >= s.separation_m);
  // They did meet: closer than a cell apart inside the corridor, so the separation was at stake.
  CHECK(r.min_separation_m < 1000.0);
  REQUIRE(r.closest.size() == 1);
  CHECK(r.closest[0].a == 1);
  CHECK(r.closest[0].b == 2);
}

TEST_CASE("Four vehicles crossing at one pass keep the separation and all arrive", "[fleet]") {
  const Scenario s = hexnav::test::load("fleet-cross-4");
  const FleetResult r = fly_ok(s, icaco_planner());
  INFO(fleet_text(s, r));
  CHECK(r.all_reached());
  CHECK(r.separation_violations == 0);
  CHECK(r.closest.size() == 6);
}

TEST_CASE("Eight vehicles on the 30x30 terrain with pop-ups keep the separation and all arrive", "[fleet]") {
  const Scenario s = hexnav::test::load("fleet-terrain-30-8");
  const FleetResult r = fly_ok(s, icaco_planner());
  INFO(fleet_text(s, r));
  CHECK(r.all_reached());
  CHECK(r.separation_violations == 0);
  CHECK(r.violations() == 0);
  // The launches are kept: vehicle 8 took off at 15 s, its record starts then.
  CHECK(r.vehicles[7].launch_s == 15.0);
}

TEST_CASE("A fleet flight is deterministic: the same seed gives the same trajectories", "[fleet]") {
  const Scenario s = hexnav::test::load("fleet-corridor-2");
  FlightOptions o = options_for(s);
  const Result<FleetResult> a = fly_fleet(s, o, icaco_planner());
  const Result<FleetResult> b = fly_fleet(s, o, icaco_planner());
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  for (std::size_t i = 0; i < a->vehicles.size(); ++i) {
    CHECK(trajectory_csv(a->vehicles[i].flight) == trajectory_csv(b->vehicles[i].flight));
  }
}

TEST_CASE("A vehicle held mid-flight in the corridor: the other keeps the separation from it", "[fleet]") {
  const Scenario s = hexnav::test::load("fleet-corridor-2");
  FlightOptions o = options_for(s);
  // Vehicle 2 stops (a ground station's HOLD) at 80 s, near the corridor, for 160 s: vehicle 1
  // meets a vehicle that does not move out of its way.
  o.holds.push_back({2, 80.0, 240.0});
  const Result<FleetResult> r = fly_fleet(s, o, icaco_planner());
  REQUIRE(r.ok());
  INFO(fleet_text(s, *r));
  check_fleet(s, *r, o);
  CHECK(r->all_reached());
  CHECK(r->separation_violations == 0);
  // Vehicle 2 did hold; vehicle 1 came to it during the hold and stayed off (in a corridor one cell
  // wide it does not squeeze past a stopped vehicle: it waits, replans, and goes on once vehicle 2
  // moves again).
  const auto& v2 = r->vehicles[1].flight;
  long held = 0;
  for (const Sample& m : v2.samples) held += m.reason == executive::Reason::hold_commanded ? 1 : 0;
  CHECK(held > 1500);
  REQUIRE(r->closest.size() == 1);
  const double t_close = r->closest[0].t_s;
  INFO("closest at " << t_close << " s");
  CHECK(t_close > 80.0);
  CHECK(t_close <= 240.0 + 1e-9);
  CHECK(r->min_separation_m >= s.separation_m);
}

TEST_CASE("Seeded random campaign: fleets of 2 to 8 vehicles, 0 violations", "[fleet][campaign]") {
  const Scenario base = hexnav::test::load("terrain-20");
  int flights = 0, vehicles = 0, reached = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Rng rng(seed * 1000003);
    Scenario s = base;
    s.name = "campaign-" + std::to_string(seed);
    const int n = 2 + rng.below(7);
    const Grid& g = s.map.grid();
    std::vector<Cell> starts;
    for (int i = 0; i < n; ++i) {
      FleetVehicle v;
      v.id = i + 1;
      for (;;) {
        v.start = {rng.below(g.rows()), rng.below(g.cols())};
        v.goal = {rng.below(g.rows()), rng.below(g.cols())};
        if (!s.map.is_free(v.start) || !s.map.is_free(v.goal) || v.start == v.goal) continue;
        if (std::find(starts.begin(), starts.end(), v.start) != starts.end()) continue;
        // Far enough apart to be a flight, and reachable.
        if (distance(g.center(v.start), g.center(v.goal)) < 6000.0 || !s.map.reachable(v.start, v.goal)) continue;
        // Neighbouring starts would begin inside each other's separation: not a fair launch.
        bool close = false;
        for (Cell c : starts) close = close || distance(g.center(c), g.center(v.start)) < 2.0 * s.separation_m;
        if (close) continue;
        break;
      }
      v.launch_s = rng.below(3) * 10.0;
      starts.push_back(v.start);
      s.vehicles.push_back(v);
    }
    s.start = s.vehicles[0].start;
    s.goal = s.vehicles[0].goal;
    INFO("seed " << seed << ", " << n << " vehicles");
    const FleetResult r = fly_ok(s, exact_planner(), seed);
    CHECK(r.separation_violations == 0);
    CHECK(r.violations() == 0);
    ++flights;
    vehicles += n;
    for (const auto& v : r.vehicles) reached += v.flight.reached ? 1 : 0;
  }
  INFO(reached << " of " << vehicles << " vehicles reached their goals in " << flights << " fleets");
  // Every vehicle either arrives or holds safely for a stated reason (check_flight_end); these
  // open-terrain fleets all arrive.
  CHECK(reached == vehicles);
}
