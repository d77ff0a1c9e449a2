#pragma once

// The flight as Foxglove's well-known schemas (docs/bridge.md#channels), JSON message encoding:
// foxglove.SceneUpdate for the map, the threats, the paths and the trails, foxglove.FrameTransform
// for each vehicle's pose. Pure functions of plain values (no DDS): the bridge's DDS side calls
// them with what it took. Frame "map" is hexnav's map frame (x east, y north, m; docs/model.md),
// each vehicle's frame "vehicle_<id>".
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hexnav/common/geodetic.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vec2.hpp"

namespace hexnav::bridge {

struct Rgba {
  double r, g, b, a;
};
// Vehicle `id`'s colour (the same palette as the page's and flight.svg's order).
Rgba vehicle_color(std::uint32_t id);

// The map: a triangle list of every obstacle cell (entity "map/obstacles"), a cylinder per static
// threat zone ("threat/<name>") and the grid's outline ("map/bounds").
std::string map_scene(const Scenario& s, std::int64_t t_ns);
// Vehicle `vehicle`'s current path (entity "path/<vehicle>", replacing the last: a replan) as a
// line strip through its key nodes, with the plan id in its metadata.
std::string path_scene(std::uint32_t vehicle, std::uint32_t plan_id, std::span<const Vec2> key_nodes_m, std::int64_t t_ns);
// A pop-up threat that appeared (entity "popup/<source>/<threat>": a red cylinder and its name).
std::string popup_scene(std::uint32_t source, std::int32_t threat, std::string_view name, Vec2 center_m, double radius_m,
                        std::int64_t t_ns);
// A pop-up withdrawn (disposed by its source): the deletion of its entity.
std::string popup_deletion(std::uint32_t source, std::int32_t threat, std::int64_t t_ns);
// Vehicle `vehicle`'s trail (entity "trail/<vehicle>"): a line strip of its recent positions.
std::string trail_scene(std::uint32_t vehicle, std::span<const Vec2> points_m, std::int64_t t_ns);
// Vehicle `vehicle`'s pose: map -> vehicle_<id>, heading as a rotation about z.
std::string frame_transform(std::uint32_t vehicle, Vec2 position_m, double heading_rad, std::int64_t t_ns);
// foxglove.LocationFix of a vehicle on the Earth (a mission with a geodetic origin): frame
// "vehicle_<id>", covariance unknown.
std::string location_fix(std::uint32_t vehicle, const GeoPoint& p, std::int64_t t_ns);

}  // namespace hexnav::bridge
