#pragma once

// Geofences on the map (docs/scenarios.md#geofences): closed polygons and circles, in map-frame
// metres. An exclusion fence blocks every cell whose area it touches; an inclusion fence (the
// flight area) blocks every cell not wholly inside it. Either way no flight through free cells
// enters an exclusion fence or leaves the flight area.

#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/vec2.hpp"

namespace hexnav {

struct Fence {
  enum class Shape { polygon, circle };
  Shape shape = Shape::polygon;
  bool inclusion = false;
  std::vector<Vec2> ring_m;  // polygon: closed ring (front() == back()), >= 3 distinct corners
  Vec2 center_m{};           // circle
  double radius_m = 0.0;     // circle, > 0
  bool operator==(const Fence&) const = default;
};

// Ok, or an Error (no `where`: the caller names the ring) saying what is wrong with a polygon
// ring: fewer than 4 points, not closed (last != first), zero area, or two edges that cross (not
// a simple polygon). Points must be finite.
Result<void> check_ring(const std::vector<Vec2>& ring);

// Twice the signed area of a closed ring: > 0 counter-clockwise.
double ring_signed_area2(const std::vector<Vec2>& ring);

// p inside the closed ring (even-odd rule; points on an edge count as inside).
bool point_in_ring(Vec2 p, const std::vector<Vec2>& ring);

// The cell's polygon and the fence's area (both closed sets) share a point.
bool cell_touches(const Grid& grid, Cell c, const Fence& f);
// The cell's polygon lies wholly inside the fence's area (its boundary included).
bool cell_inside(const Grid& grid, Cell c, const Fence& f);

// The cells a fence blocks: exclusion, every cell it touches; inclusion, every cell not inside.
std::vector<Cell> blocked_cells(const Grid& grid, const Fence& f);

}  // namespace hexnav
