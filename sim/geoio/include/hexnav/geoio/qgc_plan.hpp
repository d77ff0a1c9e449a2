#pragma once

// QGroundControl plan files (JSON, fileType "Plan", version 1) in and out
// (docs/scenarios.md#qgroundcontrol-plans). In: the planned home position is the origin and the
// start, the last waypoint (command 16) the goal, the geofence's exclusion polygons and circles
// obstacles, its inclusion polygon the flight area; the grid is sized to cover them. Out: the key
// nodes as waypoint items at the mission's altitude, the fences and the threat zones as geofence
// polygons and circles.

#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"

namespace hexnav::geoio {

struct PlanImportOptions {
  double spacing_m = 0.0;      // > 0, the grid's cell spacing
  Layout layout = Layout::hex;
  std::string name;            // the scenario's name ([A-Za-z0-9_.-]+)
};

struct PlanImport {
  Scenario scenario;
  // What of the file hexnav does not use, one entry each ("mission.items[0] takeoff (command 22)").
  std::vector<std::string> unused;
};

// Reads a plan. Errors: where = "SOURCE: JSON.PATH" (`plan.plan: mission.items[3].params`), what
// = what is wrong with it.
Result<PlanImport> import_qgc_plan(std::string_view json_text, std::string_view source, const PlanImportOptions& options);

// "not used: a, b, c" for the one warning line, or "" when everything was used.
std::string unused_text(const std::vector<std::string>& unused);

// The plan as a QGroundControl .plan (the scenario must have an origin): plannedHomePosition the
// origin when it lies in the start cell, else the start cell's centre; one waypoint item (command
// 16, frame 3: altitude above home) per key node after the start, at origin.flight_alt_m; the
// flight area and obstacle fences as geofence polygons and circles; each threat zone an exclusion
// circle carrying a "hexnavThreat" member (name, cost distribution) that import_qgc_plan reads
// back as the threat (QGroundControl ignores members it does not know).
std::string to_qgc_plan(const Scenario& scenario, const std::vector<Cell>& key_nodes);

}  // namespace hexnav::geoio
