#include "hexnav/bridge/scene.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace hexnav::bridge {

namespace {

using nlohmann::json;

json stamp(std::int64_t t_ns) {
  const std::int64_t t = t_ns < 0 ? 0 : t_ns;
  return {{"sec", t / 1000000000}, {"nsec", t % 1000000000}};
}
json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json quat_z(double yaw) { return {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}; }
json pose(double x, double y, double z, double yaw = 0.0) { return {{"position", vec3(x, y, z)}, {"orientation", quat_z(yaw)}}; }
json color(Rgba c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }

// An entity with every field the schema has, its primitive lists empty.
json entity(std::string id, std::int64_t t_ns, json metadata = json::array()) {
  return {{"timestamp", stamp(t_ns)}, {"frame_id", "map"},           {"id", std::move(id)},   {"lifetime", stamp(0)},
          {"frame_locked", false},    {"metadata", std::move(metadata)}, {"arrows", json::array()}, {"cubes", json::array()},
          {"spheres", json::array()}, {"cylinders", json::array()},  {"lines", json::array()}, {"triangles", json::array()},
          {"texts", json::array()},   {"models", json::array()}};
}
json kv(std::string k, std::string v) { return {{"key", std::move(k)}, {"value", std::move(v)}}; }

json line_strip(std::span<const Vec2> pts, double z, double thickness, Rgba c) {
  json points = json::array();
  for (const Vec2& p : pts) points.push_back(vec3(p.x, p.y, z));
  return {{"type", 0}, {"pose", pose(0, 0, 0)}, {"thickness", thickness}, {"scale_invariant", true}, {"points", std::move(points)},
          {"color", color(c)}, {"colors", json::array()}, {"indices", json::array()}};
}
json cylinder(Vec2 c, double r, double h, Rgba col) {
  return {{"pose", pose(c.x, c.y, h / 2)}, {"size", vec3(2 * r, 2 * r, h)}, {"bottom_scale", 1.0}, {"top_scale", 1.0},
          {"color", color(col)}};
}
json text(Vec2 at, double z, std::string s, Rgba col) {
  return {{"pose", pose(at.x, at.y, z)}, {"billboard", true}, {"font_size", 14.0}, {"scale_invariant", true},
          {"color", color(col)}, {"text", std::move(s)}};
}
std::string update(json entities, json deletions = json::array()) {
  return json{{"deletions", std::move(deletions)}, {"entities", std::move(entities)}}.dump();
}

constexpr Rgba kObstacle{0.35, 0.33, 0.30, 1.0};
constexpr Rgba kThreat{1.0, 0.55, 0.0, 0.35};
constexpr Rgba kPopup{0.9, 0.1, 0.1, 0.45};
constexpr Rgba kBounds{0.6, 0.6, 0.6, 1.0};

}  // namespace

Rgba vehicle_color(std::uint32_t id) {
  static constexpr Rgba kPalette[] = {{0.12, 0.47, 0.71, 1}, {0.84, 0.15, 0.16, 1}, {0.17, 0.63, 0.17, 1}, {0.58, 0.40, 0.74, 1},
                                      {1.00, 0.50, 0.05, 1}, {0.55, 0.34, 0.29, 1}, {0.89, 0.47, 0.76, 1}, {0.09, 0.75, 0.81, 1}};
  return kPalette[(id == 0 ? 0 : id - 1) % 8];
}

std::string map_scene(const Scenario& s, std::int64_t t_ns) {
  const Grid& g = s.map.grid();
  json obstacles = entity("map/obstacles", t_ns, json::array({kv("scenario", s.name)}));
  json tri_points = json::array();
  for (int row = 0; row < g.rows(); ++row) {
    for (int col = 0; col < g.cols(); ++col) {
      const Cell c{row, col};
      if (s.map.is_free(c)) continue;
      const Vec2 m = g.center(c);
      const auto k = g.corners(c);
      const int n = g.corner_count();
      for (int i = 0; i < n; ++i) {
        const Vec2 a = k[static_cast<std::size_t>(i)], b = k[static_cast<std::size_t>((i + 1) % n)];
        tri_points.push_back(vec3(m.x, m.y, 0));
        tri_points.push_back(vec3(a.x, a.y, 0));
        tri_points.push_back(vec3(b.x, b.y, 0));
      }
    }
  }
  obstacles["triangles"].push_back({{"pose", pose(0, 0, 0)}, {"points", std::move(tri_points)}, {"color", color(kObstacle)},
                                    {"colors", json::array()}, {"indices", json::array()}});
  json entities = json::array({std::move(obstacles)});
  const Vec2 lo = g.min_corner_m(), hi = g.max_corner_m();
  json bounds = entity("map/bounds", t_ns);
  const Vec2 box[] = {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}, {lo.x, lo.y}};
  bounds["lines"].push_back(line_strip(box, 0, 1.0, kBounds));
  entities.push_back(std::move(bounds));
  for (const ThreatZone& z : s.threats) {
    json e = entity("threat/" + z.name, t_ns, json::array({kv("kind", "static threat")}));
    e["cylinders"].push_back(cylinder(z.center_m, z.radius_m, 50.0, kThreat));
    e["texts"].push_back(text(z.center_m, 60.0, z.name, Rgba{0.6, 0.3, 0.0, 1.0}));
    entities.push_back(std::move(e));
  }
  json se = entity("map/start-goal", t_ns);
  se["texts"].push_back(text(g.center(s.start), 10.0, "start", Rgba{0.1, 0.5, 0.1, 1}));
  se["texts"].push_back(text(g.center(s.goal), 10.0, "goal", Rgba{0.1, 0.5, 0.1, 1}));
  entities.push_back(std::move(se));
  return update(std::move(entities));
}

std::string path_scene(std::uint32_t vehicle, std::uint32_t plan_id, std::span<const Vec2> key_nodes_m, std::int64_t t_ns) {
  json e = entity("path/" + std::to_string(vehicle), t_ns,
                  json::array({kv("vehicle", std::to_string(vehicle)), kv("plan_id", std::to_string(plan_id))}));
  Rgba c = vehicle_color(vehicle);
  c.a = 0.8;
  e["lines"].push_back(line_strip(key_nodes_m, 5.0, 3.0, c));
  return update(json::array({std::move(e)}));
}

std::string popup_scene(std::uint32_t source, std::int32_t threat, std::string_view name, Vec2 center_m, double radius_m,
                        std::int64_t t_ns) {
  json e = entity("popup/" + std::to_string(source) + "/" + std::to_string(threat), t_ns,
                  json::array({kv("kind", "pop-up"), kv("name", std::string(name))}));
  e["cylinders"].push_back(cylinder(center_m, radius_m, 80.0, kPopup));
  e["texts"].push_back(text(center_m, 90.0, std::string(name), Rgba{0.8, 0.0, 0.0, 1.0}));
  return update(json::array({std::move(e)}));
}

std::string popup_deletion(std::uint32_t source, std::int32_t threat, std::int64_t t_ns) {
  return update(json::array(), json::array({{{"timestamp", stamp(t_ns)},
                                             {"type", 0},
                                             {"id", "popup/" + std::to_string(source) + "/" + std::to_string(threat)}}}));
}

std::string trail_scene(std::uint32_t vehicle, std::span<const Vec2> points_m, std::int64_t t_ns) {
  json e = entity("trail/" + std::to_string(vehicle), t_ns, json::array({kv("vehicle", std::to_string(vehicle))}));
  e["lines"].push_back(line_strip(points_m, 2.0, 2.0, vehicle_color(vehicle)));
  return update(json::array({std::move(e)}));
}

std::string frame_transform(std::uint32_t vehicle, Vec2 position_m, double heading_rad, std::int64_t t_ns) {
  return json{{"timestamp", stamp(t_ns)},
              {"parent_frame_id", "map"},
              {"child_frame_id", "vehicle_" + std::to_string(vehicle)},
              {"translation", vec3(position_m.x, position_m.y, 0.0)},
              {"rotation", quat_z(heading_rad)}}
      .dump();
}

std::string location_fix(std::uint32_t vehicle, const GeoPoint& p, std::int64_t t_ns) {
  return json{{"timestamp", stamp(t_ns)},
              {"frame_id", "vehicle_" + std::to_string(vehicle)},
              {"latitude", p.lat_deg},
              {"longitude", p.lon_deg},
              {"altitude", p.alt_m},
              {"position_covariance", json::array({0, 0, 0, 0, 0, 0, 0, 0, 0})},
              {"position_covariance_type", 0}}  // UNKNOWN
      .dump();
}

}  // namespace hexnav::bridge
