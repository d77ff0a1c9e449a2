#pragma once

// A fleet flown offline (`hexnav fly` on a scenario with `vehicles:`): every vehicle's executive,
// vehicle model and truth record in one loop, each executive seeing the others' states of the
// same tick (docs/flight.md#fleets).

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/flight/loop.hpp"
#include "hexnav/mission_planner/fleet.hpp"

namespace hexnav::flight {

struct FleetVehicleResult {
  int id = 0;
  double launch_s = 0.0;
  std::uint64_t seed = 0;  // its plans' seed (planner::member_seed)
  int shared_cells = 0;    // cells of its plan shared with earlier vehicles at similar times
  std::uint64_t give_ways = 0;  // standoffs it gave way in (docs/executive.md#giving-way)
  FlightResult flight;     // times from its launch (t = 0 at take-off)
};

struct FleetResult {
  std::vector<FleetVehicleResult> vehicles;  // scenario order
  double separation_m = 0.0;
  // Least distance between two airborne vehicles over every period (closest approach of their
  // straight segments); +inf when no two were ever airborne together.
  double min_separation_m = std::numeric_limits<double>::infinity();
  int separation_violations = 0;  // (pair, period)s closer than separation_m
  std::vector<ClosestApproach> closest;  // per pair that was airborne together, nearest first
  double mission_time_s = 0.0;           // until the last vehicle ended
  double wall_ms = 0.0;
  bool all_reached() const;
  int violations() const;                // obstacle and pop-up violations of all vehicles
};

// The other vehicles' states an executive sees, as the flight's loop hands them (the executive's
// adapter does the same from the VehicleState topic over DDS).
struct FleetTruth {
  // Closest approach of two straight segments flown over one period (a0->a1, b0->b1)
  // (flight::closest_approach, the loop's).
  static double closest_approach(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, double* u_out = nullptr);
};

// Plans the fleet (planner::plan_fleet) and flies it: at every tick each airborne vehicle's
// executive steps with the others' states of that tick, then every vehicle moves. A vehicle is in
// the sky from its launch until it arrives, aborts or ends (then it has left). An Error when the
// options do not validate or a vehicle's plan finds no path.
Result<FleetResult> fly_fleet(const Scenario& scenario, const FlightOptions& options, const Planner& planner);

// The fleet's truth as the loop kept it: separation, closest approaches, mission time.
void fill_truth(FleetResult& fr, const FlightLoop& loop);

// The fleet's DIR/summary.json (docs/cli.md#fleets).
std::string fleet_summary_json(const Scenario& scenario, const FleetResult& r, std::uint64_t seed,
                               std::string_view extra_json = {});
// flight.svg for a fleet: every vehicle's plan and flight in its own colour, the closest approaches.
std::string fleet_svg(const Scenario& scenario, const FleetResult& r);
// The terminal summary: a row per vehicle and the separation line.
std::string fleet_text(const Scenario& scenario, const FleetResult& r);
// DIR/summary.json, DIR/flight.svg and DIR/vehicle-<id>/ (the single-vehicle files) per vehicle.
Result<bool> write_fleet_outputs(const std::filesystem::path& dir, const Scenario& scenario, const FleetResult& r,
                                 std::uint64_t seed, std::string_view summary_extra_json = {});

}  // namespace hexnav::flight
