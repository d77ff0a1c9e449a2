#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/fence.hpp"
#include "hexnav/common/geodetic.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/threat.hpp"
#include "hexnav/common/vehicle.hpp"

namespace hexnav {

// One `uav:` override (name -> value), kept with its line for the component that owns the
// parameter to validate (the executive, see docs/scenarios.md).
struct UavOverride {
  std::string key;
  double value = 0.0;
  int line = 0;
};

// One vehicle of a fleet (`vehicles:`, docs/scenarios.md#fleets).
struct FleetVehicle {
  int id = 1;            // > 0, unique in the scenario
  Cell start;            // a free cell, distinct from every other vehicle's start
  Cell goal;             // a free cell reachable from start
  double launch_s = 0.0; // take-off, seconds after the mission starts
  int line = 0;          // the entry's line in the file
};

inline constexpr int kMaxFleetVehicles = 32;
inline constexpr double kDefaultSeparationM = 150.0;

// A scenario file (docs/scenarios.md), validated. Reading and writing the file is
// hexnav/common/scenario_file.hpp's (a library of its own); the services get a Scenario from a
// MissionRequest's fields instead.
struct Scenario {
  std::string name;
  Map map{Grid(Layout::hex, 2, 2, 1000.0)};
  Cell start;
  Cell goal;
  CostWeights weights;
  std::vector<ThreatZone> threats;
  std::vector<Popup> popups;
  std::vector<UavOverride> uav;
  // `true_vehicle:` (docs/scenarios.md#the-true-vehicle): the simulated vehicle's limits where
  // they differ from what the executive believes (uav:'s, true_vehicle_limits()). Only the
  // simulators read it; empty: the true vehicle is the believed one.
  std::vector<UavOverride> true_vehicle;
  std::string source;  // the file it was read from, or "<string>"
  // A fleet (`vehicles:`): empty for a one-vehicle scenario. When given, start and goal above are
  // vehicles[0]'s (so single-vehicle tools see the first vehicle).
  std::vector<FleetVehicle> vehicles;
  double separation_m = kDefaultSeparationM;  // fleet.separation_m: least distance between two vehicles
  // `origin:` (docs/scenarios.md#geodetic-origin): the map frame on the Earth, or none.
  std::optional<GeoOrigin> origin;
  // `flight_area:`, `obstacle_polygons:`, `obstacle_circles:` in map metres, in that order; the
  // cells they block are obstacles of `map` already.
  std::vector<Fence> fences;

  CostModel cost_model() const { return CostModel(threats, weights); }
  bool is_fleet() const { return !vehicles.empty(); }
};

// The simulated vehicle's limits: the executive's `believed` ones with the scenario's
// `true_vehicle:` applied. An unknown key, a value out of range or limits that break a rule is an
// Error at its FILE:LINE (keys as in uav:, e.g. omega_max_degps).
Result<VehicleLimits> true_vehicle_limits(const Scenario& s, const VehicleLimits& believed);

// The scenario as vehicle i of its fleet sees it alone: start and goal that vehicle's, no fleet.
// For a one-vehicle scenario (i = 0) the scenario itself.
Scenario vehicle_scenario(const Scenario& scenario, std::size_t i);

}  // namespace hexnav
