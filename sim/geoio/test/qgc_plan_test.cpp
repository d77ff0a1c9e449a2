// QGroundControl plans in and out, GeoJSON and KML (sim/geoio). The plan files here are written
// from QGroundControl's documented Plan format (version 1).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <string>

#include "hexnav/common/geodetic.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/geoio/geojson.hpp"
#include "hexnav/geoio/qgc_plan.hpp"

using namespace hexnav;
using namespace hexnav::geoio;
using Catch::Matchers::Contains;
using Json = nlohmann::json;

namespace {

// Home at Zurich airfield-like coordinates; a 1.6 x 1.2 km flight area around it; an exclusion
// polygon and an exclusion circle between home and the goal.
Json sample_plan() {
  return Json::parse(R"({
    "fileType": "Plan", "version": 1, "groundStation": "QGroundControl",
    "mission": {
      "version": 2, "firmwareType": 12, "vehicleType": 2, "cruiseSpeed": 15, "hoverSpeed": 5,
      "plannedHomePosition": [47.3977, 8.5456, 488.0],
      "items": [
        {"type": "SimpleItem", "command": 22, "frame": 3, "autoContinue": true, "doJumpId": 1,
         "params": [0, 0, 0, null, 47.3977, 8.5456, 60]},
        {"type": "SimpleItem", "command": 16, "frame": 3, "autoContinue": true, "doJumpId": 2,
         "params": [0, 0, 0, null, 47.3990, 8.5500, 60]},
        {"type": "ComplexItem", "complexItemType": "survey", "version": 5},
        {"type": "SimpleItem", "command": 16, "frame": 3, "autoContinue": true, "doJumpId": 4,
         "params": [0, 0, 0, null, 47.4020, 8.5560, 70]},
        {"type": "SimpleItem", "command": 20, "frame": 2, "autoContinue": true, "doJumpId": 5,
         "params": [0, 0, 0, 0, 0, 0, 0]}
      ]
    },
    "geoFence": {
      "version": 2,
      "polygons": [
        {"inclusion": true, "version": 1,
         "polygon": [[47.3955, 8.5430], [47.3955, 8.5590], [47.4040, 8.5590], [47.4040, 8.5430]]},
        {"inclusion": false, "version": 1,
         "polygon": [[47.3990, 8.5510], [47.3990, 8.5525], [47.4005, 8.5525], [47.4005, 8.5510]]}
      ],
      "circles": [
        {"inclusion": false, "version": 1, "circle": {"center": [47.3985, 8.5470], "radius": 60}},
        {"inclusion": true, "version": 1, "circle": {"center": [47.3990, 8.5500], "radius": 2000}}
      ]
    },
    "rallyPoints": {"version": 2, "points": [[47.3960, 8.5440, 488], [47.4030, 8.5580, 488]]}
  })");
}

PlanImportOptions options(double spacing = 50.0) {
  PlanImportOptions o;
  o.spacing_m = spacing;
  o.name = "zurich";
  return o;
}

Result<PlanImport> import_json(const Json& j, double spacing = 50.0) { return import_qgc_plan(j.dump(), "m.plan", options(spacing)); }

std::string error_of(const Json& j, double spacing = 50.0) {
  const auto r = import_json(j, spacing);
  REQUIRE_FALSE(r);
  return r.error().to_string();
}

bool near_deg(double a, double b) { return std::abs(a - b) < 1e-9; }

}  // namespace

TEST_CASE("a QGroundControl plan becomes a scenario: home the origin and start, last waypoint the goal, fences block cells", "[geoio]") {
  const auto r = import_json(sample_plan());
  REQUIRE(r);
  const Scenario& s = r->scenario;
  REQUIRE(s.origin);
  CHECK(s.origin->point == GeoPoint{47.3977, 8.5456, 488.0});
  CHECK(s.origin->flight_alt_m == 70.0);  // the last waypoint's altitude above home
  const GeoFrame frame(*s.origin);
  const Grid& g = s.map.grid();
  CHECK(g.cell_at(frame.to_map(47.3977, 8.5456)) == std::optional<Cell>(s.start));
  CHECK(g.cell_at(frame.to_map(47.4020, 8.5560)) == std::optional<Cell>(s.goal));
  // The grid covers the flight area (1.2 km east-west, 0.95 km north-south) with a cell to spare.
  CHECK(g.max_corner_m().x - g.min_corner_m().x > 1200.0);
  CHECK(g.max_corner_m().y - g.min_corner_m().y > 945.0);
  REQUIRE(s.fences.size() == 3);  // flight area, polygon, circle
  CHECK(s.fences[0].inclusion);
  // Cells in the exclusion polygon and circle are blocked, so are cells outside the flight area.
  CHECK_FALSE(s.map.is_free(*g.cell_at(frame.to_map(47.39975, 8.55175))));
  CHECK_FALSE(s.map.is_free(*g.cell_at(frame.to_map(47.3985, 8.5470))));
  CHECK_FALSE(s.map.is_free({0, 0}));
  CHECK(s.map.is_free(*g.cell_at(frame.to_map(47.4030, 8.5450))));
  // The executive's distances sized to 50 m cells, its speed the plan's cruise speed.
  const auto uav = [&](const char* key) {
    for (const UavOverride& u : s.uav) {
      if (u.key == key) return u.value;
    }
    FAIL(key);
    return 0.0;
  };
  CHECK(uav("v_max_mps") == 15.0);
  CHECK(uav("omega_max_degps") == 103.0);  // 6 v / spacing = 1.8 rad/s
  CHECK(uav("safety_radius_m") == 12.5);
  CHECK(uav("clearance_cap_m") == 37.5);
  CHECK(uav("acceptance_radius_m") == 25.0);
  // Everything else is named.
  const std::string unused = unused_text(r->unused);
  CHECK(unused ==
        "not used: mission.items[0] takeoff (command 22), mission.items[1] waypoint (command 16), mission.items[2] survey "
        "(ComplexItem), mission.items[4] return to launch (command 20), geoFence.circles[1] inclusion circle (hexnav's flight "
        "area is the inclusion polygon), rallyPoints.points (2 rally points)");
}

TEST_CASE("bad plan files are errors naming the JSON path", "[geoio]") {
  CHECK_THAT(import_qgc_plan("{\"fileType\": ", "m.plan", options()).error().to_string(), Contains("m.plan: not valid JSON"));
  Json j = sample_plan();
  j["fileType"] = "Mission";
  CHECK(error_of(j) == "m.plan: fileType: must be \"Plan\" (a QGroundControl plan file), got \"Mission\"");
  j = sample_plan();
  j["version"] = 2;
  CHECK(error_of(j) == "m.plan: version: must be 1 (the plan format hexnav reads), got 2");
  j = sample_plan();
  j["mission"].erase("plannedHomePosition");
  CHECK(error_of(j) == "m.plan: mission.plannedHomePosition: is missing");
  j = sample_plan();
  j["mission"]["plannedHomePosition"] = {95.0, 8.0, 400.0};
  CHECK(error_of(j) == "m.plan: mission.plannedHomePosition[0]: latitude 95 is beyond +-90 degrees");
  j = sample_plan();
  j["mission"]["items"][3]["params"] = {0, 0, 0, 0, 47.4};
  CHECK(error_of(j) == "m.plan: mission.items[3].params: must be a list of 7 command parameters, got a list of 5");
  j = sample_plan();
  j["mission"]["items"][3]["params"][4] = nullptr;
  CHECK(error_of(j) == "m.plan: mission.items[3].params[4]: must be the waypoint's latitude in degrees, got null");
  j = sample_plan();
  j["mission"]["items"][3]["command"] = "16";
  CHECK(error_of(j) == "m.plan: mission.items[3].command: must be a MAVLink command number, got a string");
  j = sample_plan();
  j["mission"]["items"] = Json::array({j["mission"]["items"][0]});
  CHECK(error_of(j) == "m.plan: mission.items: has no waypoint (a SimpleItem with command 16): its last one is the goal");
  j = sample_plan();
  j["geoFence"]["polygons"][1]["polygon"] = {{47.399, 8.551}, {47.399, 8.5525}};
  CHECK(error_of(j) == "m.plan: geoFence.polygons[1].polygon: must have at least 3 corners, got 2");
  j = sample_plan();
  j["geoFence"]["polygons"][1]["inclusion"] = true;
  CHECK(error_of(j) == "m.plan: geoFence.polygons[1]: is a second inclusion polygon (the first is geoFence.polygons[0]); hexnav takes one flight area");
  j = sample_plan();
  j["geoFence"]["polygons"][1].erase("inclusion");
  CHECK(error_of(j) == "m.plan: geoFence.polygons[1].inclusion: is missing");
  j = sample_plan();
  j["geoFence"]["circles"][0]["circle"]["radius"] = -5;
  CHECK(error_of(j) == "m.plan: geoFence.circles[0].circle.radius: must be > 0 metres, got -5");
  j = sample_plan();
  j["geoFence"]["polygons"][1]["polygon"] = {{47.399, 8.551}, {47.4005, 8.5525}, {47.399, 8.5525}, {47.4005, 8.551}};
  CHECK(error_of(j) == "m.plan: geoFence.polygons[1].polygon: edges 1 and 3 of the ring cross (it must be a simple polygon)");
  j = sample_plan();
  j["mission"]["items"][3]["params"][4] = 47.3950;  // south of the flight area
  CHECK_THAT(error_of(j), Contains("m.plan: mission.items[3].params: the last waypoint (the goal) lies in cell"));
  CHECK_THAT(error_of(j), Contains("which a fence blocks"));
  CHECK(error_of(sample_plan(), 0.2) ==
        "m.plan: (the grid): --spacing 0.2 m makes a 5460 x 6043 grid over the plan's 1208 x 945 m; the most is 4096 a side: give a larger --spacing");
}

TEST_CASE("scenario -> .plan -> scenario keeps origin, start, goal, fences and threats", "[geoio]") {
  auto first = import_json(sample_plan());
  REQUIRE(first);
  Scenario s = first->scenario;
  s.threats.push_back({"radar-1", s.map.grid().center({8, 12}), 90.0, *UncertainDistribution::make(DistKind::zigzag, std::vector<double>{0.5, 1.0, 2.0})});
  const auto cells = std::vector<Cell>{s.start, s.goal};
  const std::string plan = to_qgc_plan(s, key_nodes(s.map.grid(), cells));
  const Json pj = Json::parse(plan);
  CHECK(pj["fileType"] == "Plan");
  CHECK(pj["version"] == 1);
  REQUIRE(pj["mission"]["items"].size() == 1);
  CHECK(pj["mission"]["items"][0]["command"] == 16);
  CHECK(pj["mission"]["items"][0]["params"][6] == 70.0);
  const auto again = import_qgc_plan(plan, "again.plan", options());
  REQUIRE(again);
  const Scenario& t = again->scenario;
  REQUIRE(t.origin);
  CHECK(near_deg(t.origin->point.lat_deg, s.origin->point.lat_deg));
  CHECK(near_deg(t.origin->point.lon_deg, s.origin->point.lon_deg));
  CHECK(t.map.grid().rows() == s.map.grid().rows());
  CHECK(t.map.grid().cols() == s.map.grid().cols());
  CHECK(t.start == s.start);
  CHECK(t.goal == s.goal);
  CHECK(t.map.free_count() == s.map.free_count());
  REQUIRE(t.fences.size() == s.fences.size());
  for (std::size_t i = 0; i < s.fences.size(); ++i) {
    CHECK(t.fences[i].inclusion == s.fences[i].inclusion);
    CHECK(t.fences[i].shape == s.fences[i].shape);
    CHECK(distance(t.fences[i].center_m, s.fences[i].center_m) < 1e-3);
    REQUIRE(t.fences[i].ring_m.size() == s.fences[i].ring_m.size());
    for (std::size_t k = 0; k < s.fences[i].ring_m.size(); ++k) CHECK(distance(t.fences[i].ring_m[k], s.fences[i].ring_m[k]) < 1e-3);
  }
  REQUIRE(t.threats.size() == 1);
  CHECK(t.threats[0].name == "radar-1");
  CHECK(distance(t.threats[0].center_m, s.threats[0].center_m) < 1e-3);
  CHECK(t.threats[0].cost_per_km.kind() == DistKind::zigzag);
  CHECK(again->unused.empty());
}

TEST_CASE("GeoJSON positions are longitude then latitude, rings closed and counter-clockwise, KML likewise lon,lat", "[geoio]") {
  const auto r = import_json(sample_plan());
  REQUIRE(r);
  const Scenario& s = r->scenario;
  MissionGeometry m;
  m.plan_cells = {s.start, s.goal};
  m.key_nodes = {s.start, s.goal};
  m.trajectory_m = {s.map.grid().center(s.start), s.map.grid().center(s.goal)};
  const Json gj = Json::parse(to_geojson(s, m));
  CHECK(gj["type"] == "FeatureCollection");
  const GeoFrame frame(*s.origin);
  const GeoPoint start = frame.to_geo(s.map.grid().center(s.start));
  int polygons = 0;
  for (const Json& f : gj["features"]) {
    const Json& geom = f["geometry"];
    if (f["properties"]["kind"] == "start") {
      CHECK(geom["coordinates"][0].get<double>() == Approx(start.lon_deg).margin(1e-8));
      CHECK(geom["coordinates"][1].get<double>() == Approx(start.lat_deg).margin(1e-8));
    }
    if (geom["type"] != "Polygon") continue;
    ++polygons;
    const Json& ring = geom["coordinates"][0];
    CHECK(ring.front() == ring.back());
    double area2 = 0.0;
    for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
      area2 += ring[k][0].get<double>() * ring[k + 1][1].get<double>() - ring[k + 1][0].get<double>() * ring[k][1].get<double>();
    }
    CHECK(area2 > 0.0);
  }
  CHECK(polygons == 3);
  const std::string kml = to_kml(s, m);
  CHECK_THAT(kml, Contains("<kml xmlns=\"http://www.opengis.net/kml/2.2\">"));
  CHECK_THAT(kml, Contains(fmt::format("{:.8f},{:.8f},70.0", start.lon_deg, start.lat_deg)));
}
