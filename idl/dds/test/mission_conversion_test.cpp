#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "hexnav/common/files.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"

using namespace hexnav;
using namespace hexnav::dds;

namespace {
const char* kYaml = R"(name: tiny
grid:
  rows: 4
  cols: 5
  spacing_m: 1000
  obstacles: [[1, 2], [2, 2]]
start: [0, 0]
goal: [3, 4]
threats:
  - name: radar-1
    center_m: [2000, 1500]
    radius_m: 700
    cost_per_km: {dist: zigzag, params: [0.5, 1.0, 2.0]}
uav: {v_max_mps: 40}
)";

Scenario parsed() {
  auto s = parse_scenario(kYaml, "tiny.yaml");
  REQUIRE(s);
  return *s;
}
}  // namespace

TEST_CASE("a mission request carrying a scenario file gives that scenario", "[dds][mission]") {
  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = 1;
  r->mission_id = 3;
  set_scenario_yaml(*r, kYaml, "tiny.yaml");
  auto s = scenario_from_request(*r);
  REQUIRE(s);
  CHECK(s->name == "tiny");
  CHECK(s->map.grid().rows() == 4);
  CHECK_FALSE(s->map.is_free({1, 2}));
  REQUIRE(s->uav.size() == 1);
}

TEST_CASE("the field form carries the same map, costs and overrides", "[dds][mission]") {
  const Scenario want = parsed();
  Sample<hexnav_msg_MissionRequest> r;
  r->mission_id = 9;
  set_scenario_fields(*r, want);
  auto got = scenario_from_request(*r);
  REQUIRE(got);
  CHECK(got->map.grid().cols() == 5);
  CHECK(got->map.free_count() == want.map.free_count());
  CHECK(got->start == want.start);
  CHECK(got->goal == want.goal);
  REQUIRE(got->threats.size() == 1);
  CHECK(got->threats[0].cost_per_km.expected_value() == Approx(want.threats[0].cost_per_km.expected_value()));
  REQUIRE(got->uav.size() == 1);
  CHECK(got->uav[0].key == "v_max_mps");
  CHECK(got->uav[0].value == 40.0);
}

TEST_CASE("bad mission requests are errors naming the sample and the field", "[dds][mission]") {
  const Scenario base = parsed();
  const auto error_of = [&](auto&& mutate) {
    Sample<hexnav_msg_MissionRequest> r;
    r->vehicle_id = 2;
    r->mission_id = 5;
    set_scenario_fields(*r, base);
    mutate(*r);
    auto s = scenario_from_request(*r);
    REQUIRE_FALSE(s);
    return s.error().to_string();
  };
  CHECK_THAT(error_of([](auto& r) { r.mission_id = 0; }), Catch::Contains("mission_id must be > 0"));
  CHECK_THAT(error_of([](auto& r) { r.rows = 1; }), Catch::Contains("mission_request(vehicle 2, mission 5).rows"));
  CHECK_THAT(error_of([](auto& r) { r.spacing_m = std::nan(""); }), Catch::Contains(".spacing_m"));
  CHECK_THAT(error_of([](auto& r) { r.start = {9, 9}; }), Catch::Contains(".start: [9, 9] is off the grid"));
  CHECK_THAT(error_of([](auto& r) { r.goal = {1, 2}; }), Catch::Contains(".goal: [1, 2] is an obstacle"));
  CHECK_THAT(error_of([](auto& r) { r.obstacles._buffer[0] = {40, 2}; }), Catch::Contains(".obstacles[0]"));
  CHECK_THAT(error_of([](auto& r) { r.threats._buffer[0].radius_m = -1; }), Catch::Contains(".threats[0].radius_m"));
  CHECK_THAT(error_of([](auto& r) { r.threats._buffer[0].params[0] = 5; }), Catch::Contains(".threats[0].params"));
  CHECK_THAT(error_of([](auto& r) { r.uav._buffer[0].value = INFINITY; }), Catch::Contains(".uav[0].value"));
  CHECK_THAT(error_of([](auto& r) { const int seven = 7; std::memcpy(&r.layout, &seven, sizeof seven); }), Catch::Contains(".layout"));
  // The YAML form reports FILE:LINE like the scenario loader.
  Sample<hexnav_msg_MissionRequest> r;
  r->mission_id = 1;
  set_scenario_yaml(*r, "name: x\ngrid: {rows: 1, cols: 5}\nstart: [0,0]\ngoal: [0,1]\n", "bad.yaml");
  auto s = scenario_from_request(*r);
  REQUIRE_FALSE(s);
  CHECK_THAT(s.error().to_string(), Catch::StartsWith("bad.yaml:2"));
}

TEST_CASE("a mission request with a fleet scenario gives its vehicle's mission", "[dds][mission][fleet]") {
  const char* fleet = R"(name: pair
grid:
  rows: 4
  cols: 5
  spacing_m: 1000
vehicles:
  - {id: 1, start: [0, 0], goal: [3, 4]}
  - {id: 7, start: [3, 0], goal: [0, 4]}
)";
  Sample<hexnav_msg_MissionRequest> r;
  r->mission_id = 3;
  set_scenario_yaml(*r, fleet, "pair.yaml");
  r->vehicle_id = 7;
  auto s = scenario_from_request(*r);
  REQUIRE(s);
  CHECK_FALSE(s->is_fleet());
  CHECK(s->start == Cell{3, 0});
  CHECK(s->goal == Cell{0, 4});
  r->vehicle_id = 1;
  s = scenario_from_request(*r);
  REQUIRE(s);
  CHECK(s->start == Cell{0, 0});
  r->vehicle_id = 2;
  s = scenario_from_request(*r);
  REQUIRE_FALSE(s);
  CHECK_THAT(s.error().to_string(), Catch::Matchers::Contains("2 is not one of the fleet scenario's vehicles"));
}

TEST_CASE("the origin travels typed in both forms, a bad or disagreeing one is rejected by field", "[dds][mission][geo]") {
  Scenario want = parsed();
  GeoOrigin o;
  o.point = {47.3977, 8.5456, 488.0};
  o.at_m = {100.0, -50.0};
  want.origin = o;
  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = 1;
  r->mission_id = 9;
  set_scenario_fields(*r, want);
  CHECK(r->has_origin);
  auto got = scenario_from_request(*r);
  REQUIRE(got);
  REQUIRE(got->origin);
  CHECK(*got->origin == o);

  // The YAML form with no origin: of its own takes the typed one.
  Sample<hexnav_msg_MissionRequest> y;
  y->mission_id = 4;
  set_scenario_yaml(*y, kYaml, "tiny.yaml");
  set_origin(*y, want);
  got = scenario_from_request(*y);
  REQUIRE(got);
  REQUIRE(got->origin);
  CHECK(got->origin->point == o.point);
  // ... but one whose own origin: differs is rejected.
  const std::string with_own = std::string(kYaml) + "origin: {lat_deg: 10, lon_deg: 20}\n";
  set_scenario_yaml(*y, with_own, "own.yaml");
  got = scenario_from_request(*y);
  REQUIRE_FALSE(got);
  CHECK(got.error().to_string().find("mission_request(vehicle 0, mission 4).origin: differs from the scenario's own origin:") == 0);

  r->origin.lat_deg = std::nan("");
  got = scenario_from_request(*r);
  REQUIRE_FALSE(got);
  CHECK(got.error().to_string().find("mission_request(vehicle 1, mission 9).origin.lat_deg: must be in -90..90") == 0);
  r->origin.lat_deg = 47.0;
  r->origin.lon_deg = 181.0;
  got = scenario_from_request(*r);
  REQUIRE_FALSE(got);
  CHECK(got.error().where == "mission_request(vehicle 1, mission 9).origin.lon_deg");
  // has_origin false: the numbers are not looked at.
  r->has_origin = false;
  got = scenario_from_request(*r);
  REQUIRE(got);
  CHECK_FALSE(got->origin);
}
