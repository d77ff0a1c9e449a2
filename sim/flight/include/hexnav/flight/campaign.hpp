#pragma once

// The seeded pop-up campaign (docs/experiments.md#pop-up-campaign): random missions on the
// terrain maps flown with `hexnav fly`'s engine, every hold checked by an independent search
// for a route that keeps the safety radius from every known pop-up.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hexnav/common/map.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/flight/flight.hpp"

namespace hexnav::flight {

// The independent check of a hold: is there a route from `from` to `to` that stays over free
// cells of `map` and keeps margin_m beyond the radius of every disk (and, with terrain_margin_m
// > 0, that far from every obstacle cell and the grid's edge, as IDWA's safety radius does)? A
// raster search (8-connected points step_m apart, straight steps between them), sharing no code
// with the planner's graph. A disk (or terrain) the start already lies that close to keeps only
// the start's distance (the vehicle may leave it, not go deeper). `to` inside a disk's
// keep-out: false.
struct Disk {
  Vec2 center_m;
  double radius_m = 0.0;
};
bool safe_route_exists(const Map& map, Vec2 from, Vec2 to, std::span<const Disk> disks, double margin_m,
                       double step_m = 50.0, double terrain_margin_m = 0.0);

// What one campaign mission draws (all uniform): 1..max_popups pop-ups, radius in
// [radius_min_m, radius_max_m], centred on the nominal route ahead_min_m..ahead_max_m ahead of
// where the vehicle nominally is when it appears, up to lateral_max_m off the route.
struct CampaignParams {
  int max_popups = 4;
  double radius_min_m = 250.0;
  double radius_max_m = 1100.0;
  double ahead_min_m = 1200.0;
  double ahead_max_m = 6000.0;
  double lateral_max_m = 300.0;
};

// One map of the campaign: the scenario, its nominal plan (seed 1) and how long the flight takes
// without pop-ups (to place pop-ups in time).
struct CampaignMap {
  Scenario scenario;
  FlightOptions options;
  std::vector<Vec2> route;  // the nominal plan's cell centres
  double route_m = 0.0;
  double nominal_speed_mps = 0.0;
};
// An Error when the scenario's uav: overrides are bad or the flight does not reach the goal.
Result<CampaignMap> prepare_campaign_map(const Scenario& scenario, const Planner& planner);

// The scenario of mission `seed` on `map` (deterministic).
Scenario campaign_mission(const CampaignMap& map, const CampaignParams& params, std::uint64_t seed);

struct MissionOutcome {
  std::string map;
  std::uint64_t seed = 0;
  int popups = 0;
  bool reached = false;
  std::string end_reason;
  int violations = 0;
  int replans = 0;
  bool held = false;
  bool false_dead_end = false;  // held although safe_route_exists found a route keeping the safety radius from pop-ups
  bool false_dead_end_strict = false;  // ... and from terrain (obstacle cells, the grid's edge) too
  int incursions = 0;           // flight samples inside a pop-up's disk after its appear_s, counted per pop-up
  double incursion_depth_m = 0.0;
  double incursion_time_s = 0.0;
  int deferred = 0;             // pop-ups that appeared later than scheduled
  double time_s = 0.0;
};
// `flight`, when given, receives the flight itself (popup_campaign --explain).
MissionOutcome run_campaign_mission(const CampaignMap& map, const Scenario& mission, std::uint64_t seed,
                                    const Planner& planner, FlightResult* flight = nullptr);

// What a flight did, for a person: its pop-ups (centre, radius, when they appeared) and every
// replan (time, reason, where from, the answer's key nodes or why none).
std::string explain_flight(const Scenario& mission, const FlightResult& r);

// One CSV line per mission (campaign_csv_header() first).
std::string campaign_csv_header();
std::string campaign_csv_line(const MissionOutcome& o);

}  // namespace hexnav::flight
