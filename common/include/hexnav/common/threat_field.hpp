#pragma once

#include <cstdint>
#include <limits>
#include <memory>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/vec2.hpp"

namespace hexnav {

// What a distance query found nearest.
enum class ThreatKind : std::uint8_t {
  none,      // nothing within the query's range
  obstacle,  // an obstacle cell of the map (a prism over its hexagon or square)
  boundary,  // outside the flight area: a cell of the ring just outside the grid
  popup,     // an active pop-up threat (a disk: a sphere cut by the query plane)
};
const char* to_string(ThreatKind kind);

// Which kinds a query looks at (bit mask of 1 << ThreatKind).
using ThreatMask = std::uint8_t;
inline constexpr ThreatMask kMaskObstacles = 1u << static_cast<unsigned>(ThreatKind::obstacle);
inline constexpr ThreatMask kMaskBoundary = 1u << static_cast<unsigned>(ThreatKind::boundary);
inline constexpr ThreatMask kMaskPopups = 1u << static_cast<unsigned>(ThreatKind::popup);
inline constexpr ThreatMask kMaskTerrain = kMaskObstacles | kMaskBoundary;
inline constexpr ThreatMask kMaskAll = kMaskTerrain | kMaskPopups;

// The answer to a distance query.
struct Proximity {
  // Distance in metres from the query point/segment to the nearest thing (>= 0); 0 with
  // contact. When nothing lies within the query's range: range (possibly +inf), kind none.
  double distance_m = std::numeric_limits<double>::infinity();
  bool contact = false;  // the query point/segment touches or is inside the thing
  ThreatKind kind = ThreatKind::none;
  // obstacle/boundary: the cell (boundary cells lie off the grid: row -1, rows, col -1, cols).
  Cell cell{};
  int popup_slot = -1;  // popup: its slot
  // The nearest point on the thing, map frame. With contact, the thing's centre (cell centre or
  // pop-up centre) instead: FCL gives no nearest points for penetrating shapes.
  Vec2 point_m{};
};

// Obstacles and pop-up threats as FCL collision objects, answering "how far is the nearest one"
// for points and straight swept segments (docs/executive.md#threat-field).
//
// The map is planar; FCL works in 3-D, so obstacles are upright solids (hexagonal prism, box)
// of height `2 * half_height_m` centred on z = 0, pop-ups are spheres centred on z = 0, and
// queries sit at z = 0, where each solid's cross-section is exactly its 2-D shape.
// Static things (obstacle cells, the boundary ring) go into one broadphase manager built once;
// pop-ups have `popup_capacity` preallocated slots in a second manager, so adding, moving or
// removing one never allocates.
//
// Distances are unsigned (FCL's GJK, GST_INDEP): a query that touches or penetrates reports
// contact with distance 0 (docs/platform.md: never GST_INDEP with signed distance).
//
// Not thread-safe: queries reuse internal query objects. Use one ThreatField per thread.
class ThreatField {
 public:
  explicit ThreatField(const Map& map, int popup_capacity = 32, double half_height_m = 1000.0);
  ~ThreatField();
  ThreatField(const ThreatField&) = delete;
  ThreatField& operator=(const ThreatField&) = delete;
  ThreatField(ThreatField&&) noexcept;
  ThreatField& operator=(ThreatField&&) noexcept;

  const Grid& grid() const;
  int obstacle_count() const;  // obstacle cells registered
  int boundary_count() const;  // ring cells registered

  // Pop-ups. set_popup places (or moves/resizes) the pop-up in `slot` (0 <= slot < capacity,
  // radius_m > 0, both asserted) and makes it active; remove_popup deactivates it. No allocation.
  int popup_capacity() const;
  int active_popup_count() const;
  bool popup_active(int slot) const;
  void set_popup(int slot, Vec2 center_m, double radius_m);
  void remove_popup(int slot);
  void clear_popups();

  // Nearest thing of the kinds in `mask` to point p. Things farther than range_m may be skipped
  // (then distance_m = range_m, kind none): a finite range makes queries much cheaper.
  // range_m >= 0 (asserted): a distance is never negative, so a negative range asks nothing.
  Proximity nearest(Vec2 p, double range_m = std::numeric_limits<double>::infinity(),
                    ThreatMask mask = kMaskAll);
  // The same for the straight segment a-b (the swept path of a point moving from a to b).
  Proximity nearest_along(Vec2 a, Vec2 b, double range_m = std::numeric_limits<double>::infinity(),
                          ThreatMask mask = kMaskAll);

  // FCL distance queries made since construction (narrowphase calls are not counted).
  std::uint64_t query_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexnav
