#pragma once

// A mission on the map as GeoJSON (RFC 7946) and KML 2.2 (docs/cli.md#hexnav-export): the
// flight area and obstacle fences, the threat zones, the pop-ups, the planned path (cell centres),
// its key nodes, start and goal, and the flown trajectory. Coordinates [longitude, latitude]
// (WGS84); polygon rings closed, exterior rings counter-clockwise (the right-hand rule); circles
// as 72-sided polygons.

#include <string>
#include <vector>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vec2.hpp"

namespace hexnav::geoio {

struct MissionGeometry {
  std::vector<Cell> plan_cells;    // start ... goal, may be empty
  std::vector<Cell> key_nodes;     // may be empty
  std::vector<Vec2> trajectory_m;  // the flown positions, map frame; may be empty
};

// Both need scenario.origin.
std::string to_geojson(const Scenario& scenario, const MissionGeometry& m);
std::string to_kml(const Scenario& scenario, const MissionGeometry& m);

// A circle as a closed counter-clockwise ring of `sides` corners (map frame).
std::vector<Vec2> circle_ring(Vec2 center, double radius_m, int sides = 72);

}  // namespace hexnav::geoio
