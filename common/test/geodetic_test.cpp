// The map frame on WGS84 (common/geodetic), geofences (common/fence) and the scenario keys that
// use them (origin:, {lat_deg, lon_deg} points, flight_area:, obstacle_polygons:, obstacle_circles:).
#include <catch2/catch.hpp>

#include <string>

#include "hexnav/common/fence.hpp"
#include "hexnav/common/geodetic.hpp"
#include "hexnav/common/scenario_file.hpp"

using namespace hexnav;
using Catch::Matchers::Contains;

TEST_CASE("LocalCartesian gives GeographicLib's documented CartConvert example", "[geo]") {
  // GeographicLib's CartConvert(1) manual, EXAMPLES: `echo 33.3 44.4 6000 | CartConvert -l 33 44 20`
  // prints `37288.97 33374.29 5783.64` (east, north, up in metres, 2 decimals printed).
  const Enu e = local_cartesian(33.0, 44.0, 20.0, 33.3, 44.4, 6000.0);
  CHECK(e.east_m == Approx(37288.97).margin(0.01));
  CHECK(e.north_m == Approx(33374.29).margin(0.01));
  CHECK(e.up_m == Approx(5783.64).margin(0.01));
}

TEST_CASE("the map frame is east-north at the origin, shifted by at_m", "[geo]") {
  GeoOrigin o;
  o.point = {47.3977, 8.5456, 488.0};
  o.at_m = {1500.0, -250.0};
  const GeoFrame f(o);
  const Vec2 at = f.to_map(47.3977, 8.5456);
  CHECK(at.x == Approx(1500.0).margin(1e-9));
  CHECK(at.y == Approx(-250.0).margin(1e-9));
  // North is +y, east is +x.
  const Vec2 north = f.to_map(47.4077, 8.5456);
  const Vec2 east = f.to_map(47.3977, 8.5556);
  CHECK(north.y - at.y > 1000.0);
  CHECK(std::abs(north.x - at.x) < 1e-6);
  CHECK(east.x - at.x > 700.0);
  // One minute of latitude at the equator is 1842.9 m on WGS84 (meridian arc, 110574.3 m a degree).
  const GeoFrame eq(GeoOrigin{{0.0, 0.0, 0.0}, {}, 50.0});
  CHECK(eq.to_map(1.0 / 60.0, 0.0).y == Approx(1842.9).margin(0.5));
}

TEST_CASE("to_geo inverts to_map to below a micrometre over 30 km", "[geo]") {
  const GeoFrame f(GeoOrigin{{-33.86, 151.21, 30.0}, {200.0, 300.0}, 50.0});
  for (const Vec2 p : {Vec2{0, 0}, Vec2{30000, 0}, Vec2{-21000, 25000}, Vec2{12345.678, -29876.5}}) {
    const GeoPoint g = f.to_geo(p);
    const Vec2 back = f.to_map(g.lat_deg, g.lon_deg);
    CHECK(distance(back, p) < 1e-6);
  }
}

namespace {
Grid small_hex() { return Grid(Layout::hex, 10, 10, 100.0); }

bool blocked(const std::vector<Cell>& cells, Cell c) { return std::find(cells.begin(), cells.end(), c) != cells.end(); }
}  // namespace

TEST_CASE("an exclusion polygon blocks every cell its area touches, not only those whose centre it holds", "[geo][fence]") {
  const Grid g = small_hex();
  // A small triangle inside cell (2, 2) near its edge, far from its centre (cell (2, 2) is at x 200, y 173.2).
  const Vec2 c = g.center({2, 2});
  Fence f;
  f.ring_m = {c + Vec2{30, 0}, c + Vec2{40, 0}, c + Vec2{35, 8}, c + Vec2{30, 0}};
  REQUIRE(check_ring(f.ring_m).ok());
  const auto cells = blocked_cells(g, f);
  REQUIRE(cells.size() == 1);
  CHECK(cells[0] == Cell{2, 2});
  // A thin sliver across the boundary of two cells blocks both.
  f.ring_m = {c + Vec2{45, -1}, c + Vec2{55, -1}, c + Vec2{55, 1}, c + Vec2{45, 1}, c + Vec2{45, -1}};
  const auto two = blocked_cells(g, f);
  CHECK(two.size() == 2);
  CHECK(blocked(two, {2, 2}));
  CHECK(blocked(two, {2, 3}));
}

TEST_CASE("an inclusion polygon blocks every cell not wholly inside it", "[geo][fence]") {
  const Grid g = small_hex();
  Fence f;
  f.inclusion = true;
  // The rectangle around cells of rows 2..5, cols 2..5 centres, a little inside the outer ones' edges.
  f.ring_m = {{141, 143}, {563, 143}, {563, 467}, {141, 467}, {141, 143}};
  const auto cells = blocked_cells(g, f);
  for (int i = 0; i < g.cell_count(); ++i) {
    const Cell c = g.cell(i);
    bool corners_in = true;
    for (int k = 0; k < g.corner_count(); ++k) corners_in = corners_in && point_in_ring(g.corners(c)[static_cast<std::size_t>(k)], f.ring_m);
    CHECK(blocked(cells, c) == !corners_in);
  }
  CHECK(cells.size() < static_cast<std::size_t>(g.cell_count()));
}

TEST_CASE("an exclusion circle blocks the cells within its radius of their polygon", "[geo][fence]") {
  const Grid g = small_hex();
  Fence f;
  f.shape = Fence::Shape::circle;
  f.center_m = g.center({5, 5});
  f.radius_m = 10.0;  // inside one cell
  CHECK(blocked_cells(g, f).size() == 1);
  f.radius_m = 60.0;  // past the inradius (50 m): the six neighbours too
  CHECK(blocked_cells(g, f).size() == 7);
}

TEST_CASE("ring problems are named", "[geo][fence]") {
  CHECK_THAT(check_ring({{0, 0}, {1, 0}, {1, 1}}).error().what, Contains("at least 4 points"));
  CHECK_THAT(check_ring({{0, 0}, {1, 0}, {1, 1}, {0, 1}}).error().what, Contains("not closed"));
  CHECK_THAT(check_ring({{0, 0}, {1, 0}, {2, 0}, {0, 0}}).error().what, Contains("no area"));
  CHECK_THAT(check_ring({{0, 0}, {3, 0}, {0, 2}, {1, 2}, {0, 0}}).error().what, Contains("cross"));
  CHECK(check_ring({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}).ok());
}

namespace {
const std::string kGeoHead = R"(name: geo
grid:
  rows: 10
  cols: 10
  spacing_m: 100
origin: {lat_deg: 47.3977, lon_deg: 8.5456, alt_m: 488}
)";

std::string error_of(const std::string& yaml) {
  const auto s = parse_scenario(yaml, "g.yaml");
  REQUIRE_FALSE(s);
  return s.error().to_string();
}
}  // namespace

TEST_CASE("with an origin, start, goal, centres and fences may be latitude/longitude", "[geo][scenario]") {
  const GeoFrame f(GeoOrigin{{47.3977, 8.5456, 488.0}, {}, 50.0});
  const GeoPoint goal = f.to_geo({800.0, 7.0 * 86.6});  // in cell (7, 8)
  const GeoPoint centre = f.to_geo({400.0, 400.0});
  char text[1024];
  std::snprintf(text, sizeof text,
                "start: {lat_deg: 47.3977, lon_deg: 8.5456}\n"
                "goal: {lat_deg: %.9f, lon_deg: %.9f}\n"
                "obstacle_polygons:\n"
                "  - [[430, 0], [470, 0], [470, 300], [430, 300], [430, 0]]\n"
                "threats:\n"
                "  - {name: r, center_m: {lat_deg: %.9f, lon_deg: %.9f}, radius_m: 50, cost_per_km: {dist: constant, params: [1]}}\n",
                goal.lat_deg, goal.lon_deg, centre.lat_deg, centre.lon_deg);
  const auto s = parse_scenario(kGeoHead + text, "g.yaml");
  REQUIRE(s);
  REQUIRE(s->origin);
  CHECK(s->origin->point.lat_deg == 47.3977);
  CHECK(s->start == Cell{0, 0});
  CHECK(s->goal == Cell{7, 8});
  CHECK(s->threats[0].center_m.x == Approx(400.0).margin(1e-6));
  CHECK_FALSE(s->map.is_free({0, 4}));  // the polygon x 430..470 touches (0, 4) (x 350..450) and (0, 5)
  CHECK_FALSE(s->map.is_free({0, 5}));
  CHECK(s->map.is_free({0, 3}));
  // to_yaml writes the origin and the fence back; parsing that gives the same map.
  const auto again = parse_scenario(to_yaml(*s), "again.yaml");
  REQUIRE(again);
  CHECK(again->origin == s->origin);
  CHECK(again->map.free_count() == s->map.free_count());
  REQUIRE(again->fences.size() == 1);
  CHECK(distance(again->fences[0].ring_m[1], s->fences[0].ring_m[1]) < 1e-3);
}

TEST_CASE("geodetic errors name the file and line", "[geo][scenario]") {
  CHECK(error_of("name: geo\ngrid: {rows: 4, cols: 4, spacing_m: 100}\norigin: {lat_deg: 91, lon_deg: 8}\nstart: [0, 0]\ngoal: [3, 3]\n") ==
        "g.yaml:3: origin.lat_deg must be a finite number in -90..90 (degrees), got 91");
  CHECK_THAT(error_of(kGeoHead + "start: {lat_deg: 47.5, lon_deg: 8.5456}\ngoal: [3, 3]\n"),
             Contains("g.yaml:7: start lies outside the grid"));
  CHECK_THAT(error_of(kGeoHead + "start: [0, 0]\ngoal: {lat_deg: -90.5, lon_deg: 8}\n"),
             Contains("g.yaml:8: goal.lat_deg must be a finite number in -90..90"));
  CHECK_THAT(error_of(kGeoHead + "obstacle_polygons:\n  - [[100, 100], [200, 100], [200, 200]]\nstart: [0, 0]\ngoal: [9, 9]\n"),
             Contains("g.yaml:8: obstacle_polygons[0]: a ring needs at least 4 points"));
  CHECK_THAT(error_of(kGeoHead + "obstacle_polygons:\n  - [[100, 100], [200, 100], [200, 200], [100, 201]]\nstart: [0, 0]\ngoal: [9, 9]\n"),
             Contains("g.yaml:8: obstacle_polygons[0]: the ring is not closed"));
  CHECK_THAT(error_of(kGeoHead + "obstacle_circles:\n  - {center: [50000, 0], radius_m: 10}\nstart: [0, 0]\ngoal: [9, 9]\n"),
             Contains("g.yaml:8: obstacle_circles[0] lies outside the grid: it blocks no cell"));
  CHECK_THAT(error_of("name: geo\ngrid: {rows: 4, cols: 4, spacing_m: 100}\nstart: {lat_deg: 1, lon_deg: 2}\ngoal: [3, 3]\n"),
             Contains("g.yaml:3: start must be [row, col] with two integers, got a mapping (a {lat_deg, lon_deg} point needs the scenario's origin:"));
  CHECK_THAT(error_of(kGeoHead + "obstacle_circles:\n  - {center: [0, 0], radius_m: 30}\nstart: [0, 0]\ngoal: [9, 9]\n"),
             Contains("g.yaml:9: start [0, 0] is on an obstacle"));
}

TEST_CASE("without an origin nothing changes", "[geo][scenario]") {
  const auto s = parse_scenario("name: plain\ngrid: {rows: 4, cols: 4, spacing_m: 100}\nstart: [0, 0]\ngoal: [3, 3]\n", "p.yaml");
  REQUIRE(s);
  CHECK_FALSE(s->origin);
  CHECK(s->fences.empty());
  CHECK(to_yaml(*s).find("origin") == std::string::npos);
}
