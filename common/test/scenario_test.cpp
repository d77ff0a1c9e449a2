// The scenario format (scenario.cpp): pictures, layouts, to_yaml round trips, files and the
// error format. The rule-by-rule errors are in scenario_rules_test.cpp, fleets in
// scenario_fleet_test.cpp.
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

TEST_CASE("a picture's first line is the top row, S and G mark start and goal", "[scenario]") {
  const Scenario s = parse_ok(with_picture(
      "    ....G\n"
      "    .##..\n"
      "    .#...\n"
      "    S....\n"));
  CHECK(s.name == "t");
  CHECK(s.source == "t.yaml");
  CHECK(s.map.grid().layout() == Layout::hex);  // default
  CHECK(s.map.grid().rows() == 4);
  CHECK(s.map.grid().cols() == 5);
  CHECK(s.map.grid().spacing_m() == 1000.0);
  CHECK(s.start == Cell{0, 0});
  CHECK(s.goal == Cell{3, 4});
  CHECK_FALSE(s.map.is_free(Cell{2, 1}));
  CHECK_FALSE(s.map.is_free(Cell{2, 2}));
  CHECK_FALSE(s.map.is_free(Cell{1, 1}));
  CHECK(s.map.free_count() == 17);
  CHECK(s.weights.k1 == 1.0);  // defaults
  CHECK(s.weights.k2 == 1.0);
  CHECK(s.threats.empty());
  CHECK(s.popups.empty());
  CHECK(s.uav.empty());
}

TEST_CASE("no picture means all free, obstacles are added, the full example parses", "[scenario]") {
  const Scenario base = parse_ok(kBase);
  CHECK(base.map.free_count() == 20);

  const Scenario s = parse_ok(kFull);
  CHECK(s.map.grid().rows() == 20);
  CHECK(s.map.free_count() == 398);
  CHECK_FALSE(s.map.is_free(Cell{3, 4}));
  CHECK_FALSE(s.map.is_free(Cell{3, 5}));
  CHECK(s.weights.k1 == 2.5);
  REQUIRE(s.threats.size() == 2);
  CHECK(s.threats[0].name == "radar-1");
  CHECK(s.threats[0].center_m == Vec2{5000.0, 8000.0});
  CHECK(s.threats[0].radius_m == 2000.0);
  CHECK(s.threats[0].cost_per_km.kind() == DistKind::zigzag);
  CHECK(s.threats[0].cost_per_km.expected_value() == Approx(1.125));
  CHECK(s.threats[1].name == "EM site 2");
  CHECK(s.threats[1].center_m == Vec2{-10.5, 1000.0});
  CHECK(s.threats[1].cost_per_km.kind() == DistKind::lognormal);
  REQUIRE(s.popups.size() == 1);
  CHECK(s.popups[0].name == "sam-1");
  CHECK(s.popups[0].appear_s == 40.0);
  CHECK(s.popups[0].radius_m == 800.0);
  REQUIRE(s.uav.size() == 2);
  CHECK(s.uav[0].key == "max_speed_mps");
  CHECK(s.uav[0].value == 40.0);
  CHECK(s.uav[0].line == 30);
  CHECK(s.uav[1].key == "safety_radius_m");
  CHECK(s.uav[1].value == 150.5);
  CHECK(s.uav[1].line == 31);
}

TEST_CASE("square8 layout, picture plus obstacles, empty optional sections", "[scenario]") {
  const Scenario s = parse_ok(
      "name: sq.8_x\n"
      "grid:\n"
      "  layout: square8\n"
      "  rows: 3\n"
      "  cols: 3\n"
      "  spacing_m: 2.5e2\n"
      "  map: |-\n"
      "    ..G\n"
      "    .#.\n"
      "    ...\n"
      "  obstacles: [[0, 2]]\n"
      "start: [0, 0]\n"
      "goal: [2, 2]\n"
      "cost: {k1: 0, k2: 3}\n"
      "threats:\n"
      "popups: []\n"
      "uav: {}\n");
  CHECK(s.map.grid().layout() == Layout::square8);
  CHECK(s.map.grid().spacing_m() == 250.0);
  CHECK_FALSE(s.map.is_free(Cell{1, 1}));
  CHECK_FALSE(s.map.is_free(Cell{0, 2}));
  CHECK(s.map.free_count() == 7);
  CHECK(s.weights.k1 == 0.0);
  CHECK(s.weights.k2 == 3.0);
  CHECK(s.threats.empty());
}

TEST_CASE("to_yaml writes a canonical file that parses back to the same scenario", "[scenario]") {
  const Scenario a = parse_ok(kFull);
  const std::string text = to_yaml(a);
  const Scenario b = parse_ok(text);
  check_same(a, b);
  CHECK(to_yaml(b) == text);  // canonical: writing twice gives the same text
  CHECK_THAT(text, Catch::Matchers::Contains("name: u-trap-20\n"));
  CHECK_THAT(text, Catch::Matchers::Contains("  - name: \"EM site 2\"\n"));
  CHECK_THAT(text, Catch::Matchers::Contains("    cost_per_km: {dist: zigzag, params: [0.5, 1, 2]}\n"));
  CHECK_THAT(text, Catch::Matchers::Contains("  map: |\n"));

  const Scenario c = parse_ok(with_picture(
      "    ....G\n"
      "    .##..\n"
      "    .#...\n"
      "    S....\n"));
  const std::string picture_text = to_yaml(c);
  CHECK_THAT(picture_text, Catch::Matchers::Contains("    ....G\n    .##..\n    .#...\n    S....\n"));
  check_same(c, parse_ok(picture_text));
}

TEST_CASE("load_scenario reads a file and names it in errors", "[scenario]") {
  const auto dir = std::filesystem::temp_directory_path() / "hexnav_scenario_test";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.yaml";
  const auto bad = dir / "bad.yaml";
  std::ofstream(good) << kBase;
  std::ofstream(bad) << kBase << "bogus: 1\n";

  const auto g = load_scenario(good);
  REQUIRE(g.ok());
  CHECK(g->source == good.string());

  const auto b = load_scenario(bad);
  REQUIRE_FALSE(b.ok());
  CHECK(b.error().where == bad.string() + ":8");
  CHECK(b.error().to_string() == bad.string() + ":8: " + b.error().what);

  const auto missing = load_scenario(dir / "missing.yaml");
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().where == (dir / "missing.yaml").string());
  CHECK_THAT(missing.error().what, Catch::Matchers::Contains("cannot open"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("the exact message format", "[scenario]") {
  const auto r = parse_scenario("name: u\ngrid:\n  rows: 20\n  cols: 5000\n  spacing_m: 1000\nstart: [0, 0]\ngoal: [1, 1]\n",
                                "u.yaml");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().to_string() == "u.yaml:4: grid.cols must be an integer in 2..4096, got 5000");
}
