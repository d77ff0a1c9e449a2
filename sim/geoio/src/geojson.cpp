// GeoJSON (RFC 7946) and KML 2.2 of a mission (docs/cli.md#hexnav-export).
#include "hexnav/geoio/geojson.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "hexnav/common/fence.hpp"
#include "hexnav/common/geodetic.hpp"

namespace hexnav::geoio {
namespace {

using Json = nlohmann::ordered_json;

// A closed ring, counter-clockwise in the map frame (east-north), so counter-clockwise in
// longitude/latitude too: RFC 7946's right-hand rule for exterior rings.
std::vector<Vec2> ccw_closed(std::vector<Vec2> ring) {
  if (!(ring.front() == ring.back())) ring.push_back(ring.front());
  if (ring_signed_area2(ring) < 0.0) std::reverse(ring.begin(), ring.end());
  return ring;
}

// One feature of the export, in the map frame: a polygon ring, a line or a point.
struct Shape {
  enum class Kind { polygon, line, point } kind;
  std::vector<Vec2> points;
  Json properties;
  std::string name;
};

std::vector<Shape> shapes_of(const Scenario& s, const MissionGeometry& m) {
  const Grid& grid = s.map.grid();
  std::vector<Shape> out;
  for (const Fence& f : s.fences) {
    const bool circle = f.shape == Fence::Shape::circle;
    Json p = {{"kind", f.inclusion ? "flight_area" : "obstacle"}, {"shape", circle ? "circle" : "polygon"}};
    if (circle) p["radius_m"] = f.radius_m;
    out.push_back({Shape::Kind::polygon, circle ? circle_ring(f.center_m, f.radius_m) : ccw_closed(f.ring_m), p,
                   f.inclusion ? "flight area" : "obstacle"});
  }
  for (const ThreatZone& z : s.threats) {
    out.push_back({Shape::Kind::polygon, circle_ring(z.center_m, z.radius_m),
                   {{"kind", "threat"}, {"name", z.name}, {"radius_m", z.radius_m}, {"expected_cost_per_km", z.cost_per_km.expected_value()}},
                   z.name});
  }
  for (const Popup& p : s.popups) {
    out.push_back({Shape::Kind::polygon, circle_ring(p.center_m, p.radius_m),
                   {{"kind", "popup"}, {"name", p.name}, {"radius_m", p.radius_m}, {"appear_s", p.appear_s}}, p.name});
  }
  if (m.plan_cells.size() >= 2) {
    Shape plan{Shape::Kind::line, {}, {{"kind", "plan"}, {"cells", m.plan_cells.size()}}, "plan"};
    for (Cell c : m.plan_cells) plan.points.push_back(grid.center(c));
    out.push_back(std::move(plan));
  }
  for (std::size_t i = 0; i < m.key_nodes.size(); ++i) {
    const Cell c = m.key_nodes[i];
    out.push_back({Shape::Kind::point, {grid.center(c)}, {{"kind", "key_node"}, {"index", i}, {"cell", {c.row, c.col}}},
                   "key node " + std::to_string(i)});
  }
  out.push_back({Shape::Kind::point, {grid.center(s.start)}, {{"kind", "start"}, {"cell", {s.start.row, s.start.col}}}, "start"});
  out.push_back({Shape::Kind::point, {grid.center(s.goal)}, {{"kind", "goal"}, {"cell", {s.goal.row, s.goal.col}}}, "goal"});
  if (m.trajectory_m.size() >= 2) {
    out.push_back({Shape::Kind::line, m.trajectory_m, {{"kind", "trajectory"}, {"samples", m.trajectory_m.size()}}, "trajectory"});
  }
  return out;
}

// 1e-8 degrees: about a millimetre.
double round8(double v) { return std::round(v * 1e8) / 1e8; }

}  // namespace

std::vector<Vec2> circle_ring(Vec2 center, double radius_m, int sides) {
  std::vector<Vec2> ring;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / sides;
    ring.push_back(center + Vec2{radius_m * std::cos(a), radius_m * std::sin(a)});
  }
  ring.push_back(ring.front());
  return ring;
}

std::string to_geojson(const Scenario& s, const MissionGeometry& m) {
  const GeoFrame frame(*s.origin);
  const auto position = [&](Vec2 p) {
    const GeoPoint g = frame.to_geo(p);
    return Json::array({round8(g.lon_deg), round8(g.lat_deg)});  // RFC 7946: [longitude, latitude]
  };
  Json features = Json::array();
  for (const Shape& sh : shapes_of(s, m)) {
    Json coords = Json::array();
    for (Vec2 p : sh.points) coords.push_back(position(p));
    if (sh.kind == Shape::Kind::polygon) {
      // Rounding may merge corners; the ring stays closed (first == last, both rounded alike).
      coords.back() = coords.front();
    }
    Json geometry = sh.kind == Shape::Kind::polygon ? Json{{"type", "Polygon"}, {"coordinates", Json::array({coords})}}
                    : sh.kind == Shape::Kind::line  ? Json{{"type", "LineString"}, {"coordinates", coords}}
                                                    : Json{{"type", "Point"}, {"coordinates", coords.front()}};
    Json props = sh.properties;
    props["name"] = sh.name;
    features.push_back({{"type", "Feature"}, {"geometry", geometry}, {"properties", props}});
  }
  const GeoOrigin& o = *s.origin;
  Json doc = {{"type", "FeatureCollection"},
              {"name", s.name},
              {"hexnav_origin", {{"lat_deg", o.point.lat_deg}, {"lon_deg", o.point.lon_deg}, {"alt_m", o.point.alt_m}}},
              {"features", features}};
  // "name" and "hexnav_origin" are foreign members (RFC 7946 6.1): readers ignore them. A
  // FeatureCollection may not have "properties" (7.1).
  return doc.dump(1) + "\n";
}

namespace {

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

}  // namespace

std::string to_kml(const Scenario& s, const MissionGeometry& m) {
  const GeoFrame frame(*s.origin);
  const double alt = s.origin->flight_alt_m;
  const auto coords = [&](const std::vector<Vec2>& pts) {
    std::string out;
    for (Vec2 p : pts) {
      const GeoPoint g = frame.to_geo(p);
      out += fmt::format("{:.8f},{:.8f},{:.1f} ", g.lon_deg, g.lat_deg, alt);
    }
    if (!out.empty()) out.pop_back();
    return out;
  };
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n  <name>" + xml_escape(s.name) + "</name>\n"
      "  <Style id=\"flight_area\"><LineStyle><color>ff00aa00</color><width>2</width></LineStyle><PolyStyle><fill>0</fill></PolyStyle></Style>\n"
      "  <Style id=\"obstacle\"><LineStyle><color>ff333333</color></LineStyle><PolyStyle><color>80333333</color></PolyStyle></Style>\n"
      "  <Style id=\"threat\"><LineStyle><color>ff0000ff</color></LineStyle><PolyStyle><color>400000ff</color></PolyStyle></Style>\n"
      "  <Style id=\"popup\"><LineStyle><color>ff0080ff</color></LineStyle><PolyStyle><color>400080ff</color></PolyStyle></Style>\n"
      "  <Style id=\"plan\"><LineStyle><color>ffff0000</color><width>3</width></LineStyle></Style>\n"
      "  <Style id=\"trajectory\"><LineStyle><color>ff00ffff</color><width>2</width></LineStyle></Style>\n";
  for (const Shape& sh : shapes_of(s, m)) {
    const std::string kind = sh.properties["kind"].get<std::string>();
    const std::string style = kind == "key_node" || kind == "start" || kind == "goal" ? "" : "<styleUrl>#" + kind + "</styleUrl>";
    out += "  <Placemark><name>" + xml_escape(sh.name) + "</name>" + style;
    switch (sh.kind) {
      case Shape::Kind::polygon:
        out += "<Polygon><altitudeMode>relativeToGround</altitudeMode><outerBoundaryIs><LinearRing><coordinates>" + coords(sh.points) +
               "</coordinates></LinearRing></outerBoundaryIs></Polygon>";
        break;
      case Shape::Kind::line:
        out += "<LineString><altitudeMode>relativeToGround</altitudeMode><coordinates>" + coords(sh.points) + "</coordinates></LineString>";
        break;
      case Shape::Kind::point:
        out += "<Point><altitudeMode>relativeToGround</altitudeMode><coordinates>" + coords(sh.points) + "</coordinates></Point>";
        break;
    }
    out += "</Placemark>\n";
  }
  return out + "</Document>\n</kml>\n";
}

}  // namespace hexnav::geoio
