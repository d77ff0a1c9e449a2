#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hexnav/common/files.hpp"
#include "hexnav/common/scenario_file.hpp"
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

TEST_CASE("a mission request's fields give the scenario the ground station read, number for number", "[dds][mission]") {
  const Scenario want = parsed();
  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = 1;
  r->mission_id = 3;
  REQUIRE_FALSE(set_scenario_fields(*r, want));
  CHECK(std::string(r->name) == "tiny");
  CHECK(std::string(r->source) == "tiny.yaml");
  CHECK(r->fleet._length == 0);
  auto s = scenario_from_request(*r);
  REQUIRE(s);
  CHECK(s->name == "tiny");
  CHECK(s->source == "tiny.yaml");
  CHECK(s->map.grid().rows() == 4);
  CHECK(s->map.grid().spacing_m() == want.map.grid().spacing_m());
  CHECK_FALSE(s->map.is_free({1, 2}));
  for (int i = 0; i < want.map.grid().cell_count(); ++i) CHECK(s->map.is_free(i) == want.map.is_free(i));
  // The same doubles, not near ones: a flight planned on them is the same flight.
  CHECK(s->weights.k1 == want.weights.k1);
  CHECK(s->weights.k2 == want.weights.k2);
  REQUIRE(s->threats.size() == 1);
  CHECK(s->threats[0].name == "radar-1");
  CHECK(s->threats[0].center_m == want.threats[0].center_m);
  CHECK(s->threats[0].radius_m == want.threats[0].radius_m);
  CHECK(s->threats[0].cost_per_km.kind() == want.threats[0].cost_per_km.kind());
  const auto got_p = s->threats[0].cost_per_km.params(), want_p = want.threats[0].cost_per_km.params();
  CHECK(std::vector<double>(got_p.begin(), got_p.end()) == std::vector<double>(want_p.begin(), want_p.end()));
  REQUIRE(s->uav.size() == 1);
  CHECK(s->uav[0].value == 40.0);
  CHECK(s->separation_m == want.separation_m);
  CHECK_FALSE(s->origin);
  // A request with no name gets one from its mission id.
  set_string(r->name, "");
  CHECK(scenario_from_request(*r)->name == "mission-3");
}

TEST_CASE("the field form carries the same map, costs and overrides", "[dds][mission]") {
  const Scenario want = parsed();
  Sample<hexnav_msg_MissionRequest> r;
  r->mission_id = 9;
  REQUIRE_FALSE(set_scenario_fields(*r, want));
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
    REQUIRE_FALSE(set_scenario_fields(*r, base));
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
  CHECK_THAT(error_of([](auto& r) { r.separation_m = 0; }), Catch::Contains("mission_request(vehicle 2, mission 5).separation_m: must be finite and > 0"));
  CHECK_THAT(error_of([](auto& r) { r.separation_m = std::nan(""); }), Catch::Contains(".separation_m"));
  // A bad scenario file never becomes a request: the sender reads it and reports FILE:LINE, like
  // the scenario loader (the receivers have no parser to report it with).
  const auto bad = parse_scenario("name: x\ngrid: {rows: 1, cols: 5}\nstart: [0,0]\ngoal: [0,1]\n", "bad.yaml");
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().to_string(), Catch::StartsWith("bad.yaml:2"));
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
  const auto whole = parse_scenario(fleet, "pair.yaml");
  REQUIRE(whole);
  const auto request_for = [&](std::uint32_t vehicle) {
    auto r = std::make_unique<Sample<hexnav_msg_MissionRequest>>();
    (*r)->mission_id = 3;
    (*r)->vehicle_id = vehicle;
    REQUIRE_FALSE(set_scenario_fields(**r, *whole));
    return r;
  };
  const auto r7 = request_for(7);
  CHECK((*r7)->start.row == 3);  // its own start and goal (vehicle_scenario's)
  REQUIRE((*r7)->fleet._length == 2);
  auto s = scenario_from_request(**r7);
  REQUIRE(s);
  CHECK_FALSE(s->is_fleet());
  CHECK(s->start == Cell{3, 0});
  CHECK(s->goal == Cell{0, 4});
  CHECK(s->separation_m == kDefaultSeparationM);
  const std::vector<FleetVehicle> members = fleet_of(**r7);
  REQUIRE(members.size() == 2);
  CHECK(members[0].id == 1);
  CHECK(members[0].start == Cell{0, 0});
  CHECK(members[1].id == 7);
  CHECK(members[1].goal == Cell{0, 4});
  const auto r1 = request_for(1);
  s = scenario_from_request(**r1);
  REQUIRE(s);
  CHECK(s->start == Cell{0, 0});
  // A vehicle that is not one of the fleet's: the sender refuses, naming the field...
  Sample<hexnav_msg_MissionRequest> stranger;
  stranger->mission_id = 3;
  stranger->vehicle_id = 2;
  const auto refused = set_scenario_fields(*stranger, *whole);
  REQUIRE(refused);
  CHECK(refused->to_string() == "mission_request(vehicle 2, mission 3).vehicle_id: 2 is not one of pair.yaml's vehicles");
  // ... and a receiver rejects a request whose vehicle is not among its members.
  (*r1)->vehicle_id = 2;
  s = scenario_from_request(**r1);
  REQUIRE_FALSE(s);
  CHECK(s.error().to_string() == "mission_request(vehicle 2, mission 3).vehicle_id: 2 is not one of the fleet's members");
}

TEST_CASE("bad fleet members are errors naming the member and its field", "[dds][mission][fleet]") {
  const char* fleet = R"(name: pair
grid:
  rows: 4
  cols: 5
  spacing_m: 1000
  obstacles: [[1, 2]]
vehicles:
  - {id: 1, start: [0, 0], goal: [3, 4]}
  - {id: 7, start: [3, 0], goal: [0, 4], launch_s: 5}
)";
  const auto whole = parse_scenario(fleet, "pair.yaml");
  REQUIRE(whole);
  const auto error_of = [&](auto&& mutate) {
    Sample<hexnav_msg_MissionRequest> r;
    r->vehicle_id = 7;
    r->mission_id = 5;
    REQUIRE_FALSE(set_scenario_fields(*r, *whole));
    REQUIRE(scenario_from_request(*r));
    mutate(*r);
    auto s = scenario_from_request(*r);
    REQUIRE_FALSE(s);
    return s.error().to_string();
  };
  const std::string who = "mission_request(vehicle 7, mission 5).";
  CHECK(error_of([](auto& r) { r.fleet._buffer[0].vehicle_id = 0; }) == who + "fleet[0].vehicle_id: must be in 1..2^31 - 1, got 0");
  CHECK(error_of([](auto& r) { r.fleet._buffer[0].vehicle_id = 7; }) == who + "fleet[1].vehicle_id: 7 is fleet[0]'s too");
  CHECK(error_of([](auto& r) { r.fleet._buffer[0].start = {9, 0}; }) == who + "fleet[0].start: [9, 0] is off the grid");
  CHECK(error_of([](auto& r) { r.fleet._buffer[0].goal = {1, 2}; }) == who + "fleet[0].goal: [1, 2] is an obstacle");
  CHECK(error_of([](auto& r) { r.fleet._buffer[0].start = {3, 0}; }) ==
        who + "fleet[1].start: [3, 0] is fleet[0]'s start too; starts must be distinct cells");
  CHECK(error_of([](auto& r) { r.fleet._buffer[1].launch_s = -1; }) == who + "fleet[1].launch_s: must be finite and >= 0, got -1.000000");
  CHECK(error_of([](auto& r) { r.fleet._buffer[1].goal = {3, 4}; }) ==
        who + "fleet[1]: vehicle 7's start and goal [3, 0] -> [3, 4] differ from the request's [3, 0] -> [0, 4]");
  CHECK(error_of([](auto& r) { r.separation_m = -5; }) == who + "separation_m: must be finite and > 0 (m; 150 is the scenarios' default), got -5.000000");
}

TEST_CASE("the origin travels typed, a bad one is rejected by field", "[dds][mission][geo]") {
  Scenario want = parsed();
  GeoOrigin o;
  o.point = {47.3977, 8.5456, 488.0};
  o.at_m = {100.0, -50.0};
  o.flight_alt_m = 120.0;  // not the default: it travels too (the bridge's fixes, exports)
  want.origin = o;
  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = 1;
  r->mission_id = 9;
  REQUIRE_FALSE(set_scenario_fields(*r, want));
  CHECK(r->has_origin);
  auto got = scenario_from_request(*r);
  REQUIRE(got);
  REQUIRE(got->origin);
  CHECK(*got->origin == o);

  // A scenario file's own origin: is the one sent (there is no other to disagree with).
  const auto own = parse_scenario(std::string(kYaml) + "origin: {lat_deg: 10, lon_deg: 20}\n", "own.yaml");
  REQUIRE(own);
  Sample<hexnav_msg_MissionRequest> y;
  y->mission_id = 4;
  REQUIRE_FALSE(set_scenario_fields(*y, *own));
  got = scenario_from_request(*y);
  REQUIRE(got);
  REQUIRE(got->origin);
  CHECK(*got->origin == *own->origin);

  r->origin.lat_deg = std::nan("");
  got = scenario_from_request(*r);
  REQUIRE_FALSE(got);
  CHECK(got.error().to_string().find("mission_request(vehicle 1, mission 9).origin.lat_deg: must be in -90..90") == 0);
  r->origin.lat_deg = 47.0;
  r->origin.lon_deg = 181.0;
  got = scenario_from_request(*r);
  REQUIRE_FALSE(got);
  CHECK(got.error().where == "mission_request(vehicle 1, mission 9).origin.lon_deg");
  r->origin.lon_deg = 8.5;
  r->origin_flight_alt_m = -1.0;
  got = scenario_from_request(*r);
  REQUIRE_FALSE(got);
  CHECK(got.error().to_string() == "mission_request(vehicle 1, mission 9).origin_flight_alt_m: must be in 0..100000, got -1.000000");
  // has_origin false: the numbers are not looked at.
  r->has_origin = false;
  got = scenario_from_request(*r);
  REQUIRE(got);
  CHECK_FALSE(got->origin);
}
