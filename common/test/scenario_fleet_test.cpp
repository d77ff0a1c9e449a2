// Fleet scenarios (docs/scenarios.md#fleets): vehicles, separation, and their rules.
#include "scenario_test_support.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

using namespace hexnav;
using namespace hexnav::scenario_test;

// --- fleets (docs/scenarios.md#fleets) ---

namespace {
// kBase's grid without start/goal (lines 1-5), vehicles from line 6 on.
const std::string kFleetBase =
    "name: t\n"              // 1
    "grid:\n"                // 2
    "  rows: 4\n"            // 3
    "  cols: 5\n"            // 4
    "  spacing_m: 1000\n";   // 5
}  // namespace

TEST_CASE("a fleet scenario: vehicles replace start and goal, fleet.separation_m", "[scenario][fleet]") {
  const Scenario s = parse_ok(kFleetBase +
                              "vehicles:\n"                                           // 6
                              "  - {id: 3, start: [0, 0], goal: [3, 4]}\n"            // 7
                              "  - {id: 1, start: [3, 0], goal: [0, 4], launch_s: 5}\n"  // 8
                              "fleet:\n"
                              "  separation_m: 200\n");
  REQUIRE(s.is_fleet());
  REQUIRE(s.vehicles.size() == 2);
  CHECK(s.vehicles[0].id == 3);
  CHECK(s.vehicles[0].launch_s == 0.0);
  CHECK(s.vehicles[1].id == 1);
  CHECK(s.vehicles[1].start == Cell{3, 0});
  CHECK(s.vehicles[1].goal == Cell{0, 4});
  CHECK(s.vehicles[1].launch_s == 5.0);
  CHECK(s.vehicles[1].line == 8);
  CHECK(s.separation_m == 200.0);
  // start/goal are the first vehicle's; vehicle_scenario gives each vehicle's own.
  CHECK(s.start == Cell{0, 0});
  CHECK(s.goal == Cell{3, 4});
  const Scenario two = vehicle_scenario(s, 1);
  CHECK_FALSE(two.is_fleet());
  CHECK(two.start == Cell{3, 0});
  CHECK(two.goal == Cell{0, 4});

  const Scenario d = parse_ok(kFleetBase + "vehicles:\n  - {id: 1, start: [0, 0], goal: [3, 4]}\n");
  CHECK(d.separation_m == kDefaultSeparationM);
  CHECK_FALSE(parse_ok(kBase).is_fleet());
  CHECK(parse_ok(kBase).separation_m == kDefaultSeparationM);

  // to_yaml writes the fleet back (no S/G marks) and it parses to the same vehicles.
  const Scenario back = parse_ok(to_yaml(s));
  REQUIRE(back.vehicles.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(back.vehicles[i].id == s.vehicles[i].id);
    CHECK(back.vehicles[i].start == s.vehicles[i].start);
    CHECK(back.vehicles[i].goal == s.vehicles[i].goal);
    CHECK(back.vehicles[i].launch_s == s.vehicles[i].launch_s);
  }
  CHECK(back.separation_m == 200.0);
}

TEST_CASE("fleet rules, each with its FILE:LINE", "[scenario][fleet]") {
  const std::string one = "  - {id: 1, start: [0, 0], goal: [3, 4]}\n";  // line 7
  check_error(kBase + "vehicles:\n" + one, 6, "start is not allowed with vehicles:");
  check_error(kFleetBase + "vehicles: []\n", 6, "vehicles must be a list of 1..32");
  check_error(kFleetBase + "vehicles: 3\n", 6, "vehicles must be a list of 1..32");
  check_error(kFleetBase + "fleet: {separation_m: 100}\n", 6, "fleet is only allowed with vehicles:");
  check_error(kFleetBase + "vehicles:\n" + one + "  - {id: 1, start: [3, 0], goal: [0, 4]}\n", 8,
              "vehicles[1].id 1 is already used by the vehicle on line 7");
  check_error(kFleetBase + "vehicles:\n  - {id: 0, start: [0, 0], goal: [3, 4]}\n", 7, "vehicles[0].id must be an integer in 1..");
  check_error(kFleetBase + "vehicles:\n  - {id: -2, start: [0, 0], goal: [3, 4]}\n", 7, "vehicles[0].id must be an integer");
  check_error(kFleetBase + "vehicles:\n" + one + "  - {id: 2, start: [0, 0], goal: [0, 4]}\n", 8,
              "vehicles[1].start [0, 0] is vehicle 1's start too (line 7)");
  check_error(kFleetBase + "vehicles:\n  - {id: 1, start: [0, 0], goal: [9, 4]}\n", 7, "vehicles[0].goal [9, 4] is off the grid");
  check_error(kFleetBase + "vehicles:\n  - {id: 1, start: [0, 0], goal: [0, 0]}\n", 7, "vehicle 1: goal [0, 0] is the same cell as start");
  check_error(kFleetBase + "vehicles:\n  - {id: 1, start: [0, 0]}\n", 7, "vehicles[0].goal is required");
  check_error(kFleetBase + "vehicles:\n  - {id: 1, start: [0, 0], goal: [3, 4], speed: 3}\n", 7, "unknown key 'speed' in vehicles[0]");
  check_error(kFleetBase + "vehicles:\n  - {id: 1, start: [0, 0], goal: [3, 4], launch_s: -1}\n", 7,
              "vehicles[0].launch_s must be a finite number >= 0");
  check_error(kFleetBase + "vehicles:\n" + one + "fleet:\n  separation_m: 0\n", 9, "fleet.separation_m must be a finite number > 0");
  check_error(kFleetBase + "vehicles:\n" + one + "fleet:\n  gap: 3\n", 9, "unknown key 'gap' in fleet");
  // Obstacles: a start or goal on one, an unreachable goal.
  check_error(kFleetBase + "  obstacles: [[3, 4]]\nvehicles:\n" + "  - {id: 1, start: [0, 0], goal: [3, 4]}\n", 8,
              "vehicle 1: goal [3, 4] is on an obstacle");
  check_error(kFleetBase + "  obstacles: [[0, 0]]\nvehicles:\n" + "  - {id: 4, start: [0, 0], goal: [3, 4]}\n", 8,
              "vehicle 4: start [0, 0] is on an obstacle");
  check_error(kFleetBase + "  obstacles: [[3, 3], [2, 3], [2, 4]]\nvehicles:\n" + "  - {id: 4, start: [0, 0], goal: [3, 4]}\n", 8,
              "vehicle 4: goal [3, 4] cannot be reached");
  // 33 vehicles.
  std::string many = kFleetBase + "vehicles:\n";
  for (int i = 0; i < 33; ++i) many += "  - {id: " + std::to_string(i + 1) + ", start: [0, 0], goal: [3, 4]}\n";
  check_error(many, 7, "vehicles must be a list of 1..32 vehicles");  // a block list starts at its first item
  // A picture with S/G marks in a fleet scenario.
  check_error("name: t\ngrid:\n  rows: 2\n  cols: 2\n  spacing_m: 1000\n  map: |\n    .G\n    S.\nvehicles:\n" + one, 8,
              "must not mark 'S' or 'G' in a fleet scenario");
}
