// Over 500 lines on purpose: one test file per unit (scenario.cpp); every rule of the scenario
// format has its own case with the FILE:LINE error it must give.
#include "hexnav/common/scenario.hpp"
#include "hexnav/common/rng.hpp"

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

namespace {

// A valid scenario, 7 lines long; error cases append lines from line 8 on.
const std::string kBase =
    "name: t\n"              // 1
    "grid:\n"                // 2
    "  rows: 4\n"            // 3
    "  cols: 5\n"            // 4
    "  spacing_m: 1000\n"    // 5
    "start: [0, 0]\n"        // 6
    "goal: [3, 4]\n";        // 7

// The same grid with a picture (lines 6-10), start and goal on lines 11-12.
std::string with_picture(const std::string& picture, const std::string& start = "[0, 0]",
                         const std::string& goal = "[3, 4]") {
  return "name: t\n"           // 1
         "grid:\n"             // 2
         "  rows: 4\n"         // 3
         "  cols: 5\n"         // 4
         "  map: |\n"          // 5
         + picture +           // 6..
         "  spacing_m: 1000\n"
         "start: " + start + "\n"
         "goal: " + goal + "\n";
}

// Expects parse_scenario to fail at t.yaml:line with a message containing `fragment`.
void check_error(const std::string& yaml, int line, const std::string& fragment) {
  const auto r = parse_scenario(yaml, "t.yaml");
  INFO("yaml:\n" << yaml);
  REQUIRE_FALSE(r.ok());
  INFO("error: " << r.error().to_string());
  CHECK(r.error().where == "t.yaml:" + std::to_string(line));
  CHECK_THAT(r.error().what, Catch::Matchers::Contains(fragment));
}

Scenario parse_ok(const std::string& yaml) {
  auto r = parse_scenario(yaml, "t.yaml");
  INFO("yaml:\n" << yaml);
  if (!r.ok()) FAIL(r.error().to_string());
  return std::move(r).value();
}

void check_same(const Scenario& a, const Scenario& b) {
  CHECK(a.name == b.name);
  const Grid& ga = a.map.grid();
  const Grid& gb = b.map.grid();
  REQUIRE(ga.layout() == gb.layout());
  REQUIRE(ga.rows() == gb.rows());
  REQUIRE(ga.cols() == gb.cols());
  CHECK(ga.spacing_m() == gb.spacing_m());
  for (int i = 0; i < ga.cell_count(); ++i) CHECK(a.map.is_free(i) == b.map.is_free(i));
  CHECK(a.start == b.start);
  CHECK(a.goal == b.goal);
  CHECK(a.weights.k1 == b.weights.k1);
  CHECK(a.weights.k2 == b.weights.k2);
  REQUIRE(a.threats.size() == b.threats.size());
  for (std::size_t i = 0; i < a.threats.size(); ++i) {
    CHECK(a.threats[i].name == b.threats[i].name);
    CHECK(a.threats[i].center_m == b.threats[i].center_m);
    CHECK(a.threats[i].radius_m == b.threats[i].radius_m);
    CHECK(a.threats[i].cost_per_km.kind() == b.threats[i].cost_per_km.kind());
    const auto pa = a.threats[i].cost_per_km.params();
    const auto pb = b.threats[i].cost_per_km.params();
    REQUIRE(pa.size() == pb.size());
    for (std::size_t k = 0; k < pa.size(); ++k) CHECK(pa[k] == pb[k]);
  }
  REQUIRE(a.popups.size() == b.popups.size());
  for (std::size_t i = 0; i < a.popups.size(); ++i) {
    CHECK(a.popups[i].name == b.popups[i].name);
    CHECK(a.popups[i].center_m == b.popups[i].center_m);
    CHECK(a.popups[i].radius_m == b.popups[i].radius_m);
    CHECK(a.popups[i].appear_s == b.popups[i].appear_s);
  }
  REQUIRE(a.uav.size() == b.uav.size());
  for (std::size_t i = 0; i < a.uav.size(); ++i) {
    CHECK(a.uav[i].key == b.uav[i].key);
    CHECK(a.uav[i].value == b.uav[i].value);
  }
}

// The example of docs/scenarios.md, made consistent (a 20x20 picture-less grid).
const std::string kFull =
    "name: u-trap-20\n"                                                   // 1
    "grid:\n"                                                             // 2
    "  layout: hex\n"                                                     // 3
    "  rows: 20\n"                                                        // 4
    "  cols: 20\n"                                                        // 5
    "  spacing_m: 1000\n"                                                 // 6
    "  obstacles: [[3, 4], [3, 5]]\n"                                     // 7
    "start: [0, 0]\n"                                                     // 8
    "goal: [19, 19]\n"                                                    // 9
    "cost:\n"                                                             // 10
    "  k1: 2.5\n"                                                         // 11
    "  k2: 1.0\n"                                                         // 12
    "threats:\n"                                                          // 13
    "  - name: radar-1\n"                                                 // 14
    "    center_m: [5000, 8000]\n"                                        // 15
    "    radius_m: 2000\n"                                                // 16
    "    cost_per_km: {dist: zigzag, params: [0.5, 1.0, 2.0]}\n"          // 17
    "  - name: \"EM site 2\"\n"                                           // 18
    "    center_m: [-10.5, 1e3]\n"                                        // 19
    "    radius_m: 1500.25\n"                                             // 20
    "    cost_per_km:\n"                                                  // 21
    "      dist: lognormal\n"                                             // 22
    "      params: [0.1, 0.5]\n"                                          // 23
    "popups:\n"                                                           // 24
    "  - name: sam-1\n"                                                   // 25
    "    center_m: [9000, 9500]\n"                                        // 26
    "    radius_m: 800\n"                                                 // 27
    "    appear_s: 40\n"                                                  // 28
    "uav:\n"                                                              // 29
    "  max_speed_mps: 40\n"                                               // 30
    "  safety_radius_m: 150.5\n";                                         // 31

}  // namespace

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

TEST_CASE("YAML-level errors", "[scenario]") {
  check_error("name: t\ngrid: {rows: 4, cols: [1, 2\nstart: [0, 0]\n", 3, "YAML syntax error");
  check_error("name: t\n  bad: indentation: here\n", 2, "YAML syntax error");
  check_error("", 1, "empty");
  check_error("# only a comment\n", 1, "empty");
  check_error("- name: t\n- grid: {}\n", 1, "the scenario must be a mapping");
  check_error("just text\n", 1, "the scenario must be a mapping");
  check_error(kBase + "---\nname: second\n", 8, "one YAML document; a second one starts here");
}

TEST_CASE("top-level keys", "[scenario]") {
  check_error(kBase + "bogus: 1\n", 8, "unknown key 'bogus' at top level; expected one of name, grid, start, goal");
  check_error(kBase + "Name: x\n", 8, "unknown key 'Name'");
  check_error(kBase + "start: [1, 1]\n", 8, "duplicate key 'start' at top level (first given on line 6)");
  check_error("grid: {rows: 4, cols: 5, spacing_m: 1000}\nstart: [0, 0]\ngoal: [3, 4]\n", 1, "name is required");
  check_error("name: t\ngrid: {rows: 4, cols: 5, spacing_m: 1000}\ngoal: [3, 4]\n", 1, "start is required");
  check_error("name: t\ngrid: {rows: 4, cols: 5, spacing_m: 1000}\nstart: [0, 0]\n", 1, "goal is required");
  check_error("name: t\nstart: [0, 0]\ngoal: [3, 4]\n", 1, "grid is required");
}

TEST_CASE("name", "[scenario]") {
  check_error("name: u trap\ngrid: {rows: 4, cols: 5, spacing_m: 1000}\nstart: [0, 0]\ngoal: [3, 4]\n", 1,
              "name must be letters, digits, '_', '.' and '-' only ([A-Za-z0-9_.-]+), got u trap");
  check_error("name: \"a/b\"\ngrid: {rows: 4, cols: 5, spacing_m: 1000}\nstart: [0, 0]\ngoal: [3, 4]\n", 1,
              "got \"a/b\"");
  check_error("name:\ngrid: {rows: 4, cols: 5, spacing_m: 1000}\nstart: [0, 0]\ngoal: [3, 4]\n", 1,
              "name must be a name of letters, digits, '_', '.' and '-', got nothing");
  check_error("name: [a]\ngrid: {rows: 4, cols: 5, spacing_m: 1000}\nstart: [0, 0]\ngoal: [3, 4]\n", 1,
              "got a list of 1 item");
  check_error("name: \"\"\ngrid: {rows: 4, cols: 5, spacing_m: 1000}\nstart: [0, 0]\ngoal: [3, 4]\n", 1, "name must be");
}

TEST_CASE("grid fields", "[scenario]") {
  const auto grid = [](const std::string& lines) {
    return "name: t\ngrid:\n" + lines + "start: [0, 0]\ngoal: [1, 1]\n";
  };
  check_error("name: t\ngrid: 7\nstart: [0, 0]\ngoal: [1, 1]\n", 2, "grid must be a mapping of layout, rows, cols");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m: 1\n  colour: red\n"), 6,
              "unknown key 'colour' in grid; expected one of layout, rows, cols, spacing_m, map, obstacles");
  check_error(grid("  layout: hexagon\n  rows: 4\n  cols: 5\n  spacing_m: 1\n"), 3,
              "grid.layout must be hex or square8, got hexagon");
  check_error(grid("  cols: 5\n  spacing_m: 1\n"), 3, "grid.rows is required");
  check_error(grid("  rows: 4\n  spacing_m: 1\n"), 3, "grid.cols is required");
  check_error(grid("  rows: 4\n  cols: 5\n"), 3, "grid.spacing_m is required");
  check_error(grid("  rows: 5000\n  cols: 5\n  spacing_m: 1\n"), 3, "grid.rows must be an integer in 2..4096, got 5000");
  check_error(grid("  rows: 1\n  cols: 5\n  spacing_m: 1\n"), 3, "grid.rows must be an integer in 2..4096, got 1");
  check_error(grid("  rows: abc\n  cols: 5\n  spacing_m: 1\n"), 3, "grid.rows must be an integer in 2..4096, got abc");
  check_error(grid("  rows: \"20\"\n  cols: 5\n  spacing_m: 1\n"), 3, "grid.rows must be an integer in 2..4096, got \"20\"");
  check_error(grid("  rows: 2.5\n  cols: 5\n  spacing_m: 1\n"), 3, "grid.rows must be an integer in 2..4096, got 2.5");
  check_error(grid("  rows: 0x10\n  cols: 5\n  spacing_m: 1\n"), 3, "got 0x10");
  check_error(grid("  rows: 4\n  cols: -3\n  spacing_m: 1\n"), 4, "grid.cols must be an integer in 2..4096, got -3");
  check_error(grid("  rows: 4\n  cols: 4097\n  spacing_m: 1\n"), 4, "got 4097");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m: 0\n"), 5, "grid.spacing_m must be a finite number > 0");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m: -1\n"), 5, "got -1");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m: .nan\n"), 5, "got .nan");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m: .inf\n"), 5, "got .inf");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m: 1e999\n"), 5, "got 1e999");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m: 10 m\n"), 5, "got 10 m");
  check_error(grid("  rows: 4\n  cols: 5\n  spacing_m:\n"), 5, "got nothing");
}

TEST_CASE("map picture", "[scenario]") {
  check_error(with_picture("    .....\n    .....\n    .....\n"), 5, "grid.map has 3 lines, expected 4 (grid.rows)");
  check_error(with_picture("    .....\n    .....\n    .....\n    .....\n    .....\n"), 5,
              "grid.map has 5 lines, expected 4");
  check_error(with_picture("    .....\n    ....\n    .....\n    .....\n"), 7,
              "grid.map line 2 (row 2) has 4 characters, expected 5 (grid.cols)");
  check_error(with_picture("    .....\n    .....\n    ......\n    .....\n"), 8, "line 3 (row 1) has 6 characters");
  check_error(with_picture("    .....\n    .....\n    ..x..\n    .....\n"), 8,
              "grid.map line 3 (row 1) col 2: unexpected character 'x'; expected '.' (free), '#' (obstacle), 'S' (start) or 'G' (goal)");
  check_error(with_picture("    .....\n    .....\n    .. ..\n    .....\n"), 8, "unexpected character ' '");
  check_error(with_picture("    .....\n    ....S\n    .....\n    S....\n"), 9, "second 'S'");
  check_error(with_picture("    ..G.G\n    .....\n    .....\n    .....\n"), 6, "second 'G'");
  check_error(with_picture("    .....\n    .....\n    .S...\n    .....\n"), 8,
              "grid.map puts 'S' at [1, 1] but start is [0, 0] (line 11)");
  check_error(with_picture("    G....\n    .....\n    .....\n    .....\n"), 6, "grid.map puts 'G' at [3, 0] but goal is [3, 4]");
  // A picture not written as a literal block: blamed on the map's line.
  check_error("name: t\ngrid:\n  rows: 2\n  cols: 3\n  spacing_m: 1\n  map: \"...\\n..\\n\"\nstart: [0, 0]\ngoal: [1, 1]\n", 6,
              "line 2 (row 0) has 2 characters");
  check_error("name: t\ngrid:\n  rows: 2\n  cols: 3\n  spacing_m: 1\n  map: [\"...\", \"...\"]\nstart: [0, 0]\ngoal: [1, 1]\n", 6,
              "grid.map must be a block of 2 lines of 3 characters (map: |), got a list of 2 items");
}

TEST_CASE("obstacles list", "[scenario]") {
  const auto obs = [](const std::string& value) {
    return "name: t\ngrid:\n  rows: 4\n  cols: 5\n  spacing_m: 1000\n  obstacles: " + value + "\nstart: [0, 0]\ngoal: [3, 4]\n";
  };
  check_error(obs("{a: 1}"), 6, "grid.obstacles must be a list of [row, col], got a mapping");
  check_error(obs("[[1, 1], [4, 0]]"), 6, "grid.obstacles[1] [4, 0] is off the grid; rows are 0..3, cols 0..4");
  check_error(obs("[[1, -1]]"), 6, "off the grid");
  check_error(obs("[[1]]"), 6, "grid.obstacles[0] must be [row, col] with two integers, got a list of 1 item");
  check_error(obs("[[a, 1]]"), 6, "grid.obstacles[0] must be [row, col] with two integers, got [a, 1]");
  check_error(obs("[[1.5, 1]]"), 6, "got [1.5, 1]");
  check_error("name: t\ngrid:\n  rows: 4\n  cols: 5\n  spacing_m: 1000\n  obstacles:\n    - [1, 1]\n    - [9, 9]\n"
              "start: [0, 0]\ngoal: [3, 4]\n",
              8, "grid.obstacles[1] [9, 9] is off the grid");
}

TEST_CASE("start and goal", "[scenario]") {
  const auto sg = [](const std::string& start, const std::string& goal) {
    return "name: t\ngrid:\n  rows: 4\n  cols: 5\n  spacing_m: 1000\n  obstacles: [[1, 1], [2, 2]]\nstart: " + start +
           "\ngoal: " + goal + "\n";
  };
  check_error(sg("[4, 0]", "[3, 4]"), 7, "start [4, 0] is off the grid; rows are 0..3, cols 0..4");
  check_error(sg("[0, 5]", "[3, 4]"), 7, "start [0, 5] is off the grid");
  check_error(sg("[0]", "[3, 4]"), 7, "start must be [row, col] with two integers, got a list of 1 item");
  check_error(sg("[0, 0, 0]", "[3, 4]"), 7, "got a list of 3 items");
  check_error(sg("[0.5, 0]", "[3, 4]"), 7, "start must be [row, col] with two integers, got [0.5, 0]");
  check_error(sg("zero", "[3, 4]"), 7, "start must be [row, col] with two integers, got zero");
  check_error(sg("{row: 0, col: 0}", "[3, 4]"), 7, "got a mapping");
  check_error(sg("[1, 1]", "[3, 4]"), 7, "start [1, 1] is on an obstacle");
  check_error(sg("[0, 0]", "[2, 2]"), 8, "goal [2, 2] is on an obstacle");
  check_error(sg("[0, 0]", "[-1, 2]"), 8, "goal [-1, 2] is off the grid");
  check_error(sg("[0, 0]", "[0, 0]"), 8, "goal [0, 0] is the same cell as start");
  // A full row of obstacles cuts a hex grid in two.
  check_error(with_picture("    ....G\n    .....\n    #####\n    S....\n"), 12,
              "goal [3, 4] cannot be reached from start [0, 0] over free cells");
  // square8 forbids corner cutting: a diagonal wall is closed to it, open on hex.
  const std::string diag =
      "name: t\ngrid:\n  layout: LAYOUT\n  rows: 2\n  cols: 2\n  spacing_m: 1\n  map: |\n    G#\n    #S\nstart: [0, 1]\ngoal: [1, 0]\n";
  std::string sq = diag;
  sq.replace(sq.find("LAYOUT"), 6, "square8");
  check_error(sq, 11, "cannot be reached");
  std::string hex = diag;
  hex.replace(hex.find("LAYOUT"), 6, "hex");
  CHECK(parse_scenario(hex, "t.yaml").ok());  // (0,1) and (1,0) are hex neighbours in odd-r
}

TEST_CASE("cost weights", "[scenario]") {
  check_error(kBase + "cost: 1\n", 8, "cost must be a mapping of k1, k2, got 1");
  check_error(kBase + "cost:\n  k1: 1\n  k3: 2\n", 10, "unknown key 'k3' in cost; expected one of k1, k2");
  check_error(kBase + "cost:\n  k1: -1\n", 9, "cost.k1 must be a finite number >= 0, got -1");
  check_error(kBase + "cost:\n  k2: .inf\n", 9, "cost.k2 must be a finite number >= 0, got .inf");
  check_error(kBase + "cost:\n  k2: \"1\"\n", 9, "cost.k2 must be a finite number >= 0, got \"1\"");
  check_error(kBase + "cost:\n  k1: 0\n  k2: 0.0\n", 9, "cost.k1 and cost.k2 are both 0");
  check_error(kBase + "cost:\n  k1: 1\n  k1: 2\n", 10, "duplicate key 'k1' in cost");
}

TEST_CASE("static threat zones", "[scenario]") {
  const auto threat = [](const std::string& body) { return kBase + "threats:\n  - name: r1\n" + body; };
  const std::string center = "    center_m: [100, 200]\n";
  const std::string radius = "    radius_m: 500\n";
  const std::string dist = "    cost_per_km: {dist: linear, params: [1, 2]}\n";
  // lines: 8 threats:, 9 name, 10.. body
  check_error(kBase + "threats: {r1: 1}\n", 8, "threats must be a list of threat zones, got a mapping");
  check_error(kBase + "threats:\n  - r1\n", 9, "threats[0] must be a mapping of name, center_m, radius_m, cost_per_km, got r1");
  check_error(threat(center + radius + dist + "    height_m: 3\n"), 13,
              "unknown key 'height_m' in threats[0]; expected one of name, center_m, radius_m, cost_per_km");
  check_error(kBase + "threats:\n  - center_m: [1, 2]\n" + radius + dist, 9, "threats[0].name is required");
  check_error(kBase + "threats:\n  - name: [x]\n" + center + radius + dist, 9, "threats[0].name must be a non-empty name");
  check_error(threat(radius + dist), 9, "threats[0].center_m is required");
  check_error(threat(center + dist), 9, "threats[0].radius_m is required");
  check_error(threat(center + radius), 9, "threats[0].cost_per_km is required");
  check_error(threat("    center_m: [1]\n" + radius + dist), 10,
              "threats[0].center_m must be [x, y], two finite numbers in metres, got a list of 1 item");
  check_error(threat("    center_m: [1, .nan]\n" + radius + dist), 10, "got [1, .nan]");
  check_error(threat("    center_m: [1, y]\n" + radius + dist), 10, "got [1, y]");
  check_error(threat(center + "    radius_m: 0\n" + dist), 11, "threats[0].radius_m must be a finite number > 0 (metres), got 0");
  check_error(threat(center + "    radius_m: -5\n" + dist), 11, "got -5");
  check_error(threat(center + "    radius_m: .inf\n" + dist), 11, "got .inf");
  check_error(threat(center + radius + "    cost_per_km: 3\n"), 12, "threats[0].cost_per_km must be a mapping of dist, params, got 3");
  check_error(threat(center + radius + "    cost_per_km: {dist: linear, params: [1, 2], e: 3}\n"), 12,
              "unknown key 'e' in threats[0].cost_per_km");
  check_error(threat(center + radius + "    cost_per_km: {params: [1, 2]}\n"), 12, "threats[0].cost_per_km.dist is required");
  check_error(threat(center + radius + "    cost_per_km: {dist: linear}\n"), 12, "threats[0].cost_per_km.params is required");
  check_error(threat(center + radius + "    cost_per_km: {dist: gamma, params: [1, 2]}\n"), 12,
              "threats[0].cost_per_km.dist must be linear, zigzag, normal, lognormal or constant, got gamma");
  check_error(threat(center + radius + "    cost_per_km: {dist: linear, params: 1}\n"), 12,
              "threats[0].cost_per_km.params must be a list of numbers, got 1");
  check_error(threat(center + radius + "    cost_per_km: {dist: linear, params: [1, b]}\n"), 12,
              "threats[0].cost_per_km.params[1] must be a finite number, got b");
  check_error(threat(center + radius + "    cost_per_km: {dist: linear, params: [1, .inf]}\n"), 12, "params[1] must be a finite number");
  // The distribution's own checks (UncertainDistribution::make), blamed on the params line.
  const std::string params_block = center + radius + "    cost_per_km:\n      dist: DIST\n      params: PARAMS\n";
  const auto with_dist = [&](const std::string& d, const std::string& p) {
    std::string b = params_block;
    b.replace(b.find("DIST"), 4, d);
    b.replace(b.find("PARAMS"), 6, p);
    return threat(b);
  };
  check_error(with_dist("linear", "[1, 2, 3]"), 14, "threats[0].cost_per_km.params: linear takes 2 parameters");
  check_error(with_dist("constant", "[]"), 14, "constant takes 1 parameter");
  check_error(with_dist("linear", "[2, 1]"), 14, "linear [a, b] needs a <= b");
  check_error(with_dist("zigzag", "[1, 3, 2]"), 14, "zigzag [a, b, c] needs a <= b <= c");
  check_error(with_dist("normal", "[1, 0]"), 14, "normal [e, sigma] needs sigma > 0");
  check_error(with_dist("lognormal", "[0, 2]"), 14, "lognormal [e, sigma] needs 0 < sigma < pi/sqrt(3)");
  check_error(with_dist("constant", "[-1]"), 14, "a threat cost must be >= 0 in expectation");
  check_error(with_dist("normal", "[-0.5, 1]"), 14, ">= 0 in expectation");
  // Names are unique across threats and pop-ups.
  check_error(threat(center + radius + dist + "  - name: r1\n" + center + radius + dist), 13,
              "threats[1].name 'r1' is already used by threats[0].name");
  check_error(threat(center + radius + dist) + "popups:\n  - name: r1\n    center_m: [0, 0]\n    radius_m: 1\n    appear_s: 1\n",
              14, "popups[0].name 'r1' is already used by threats[0].name");
}

TEST_CASE("pop-up threats", "[scenario]") {
  const auto popup = [](const std::string& body) { return kBase + "popups:\n  - name: p1\n" + body; };
  const std::string center = "    center_m: [100, 200]\n";
  const std::string radius = "    radius_m: 500\n";
  const std::string appear = "    appear_s: 12.5\n";
  CHECK(parse_scenario(popup(center + radius + appear), "t.yaml").ok());
  check_error(kBase + "popups: 3\n", 8, "popups must be a list of pop-up threats, got 3");
  check_error(popup(center + radius + appear + "    speed: 1\n"), 13,
              "unknown key 'speed' in popups[0]; expected one of name, center_m, radius_m, appear_s");
  check_error(kBase + "popups:\n  - center_m: [1, 2]\n" + radius + appear, 9, "popups[0].name is required");
  check_error(popup(radius + appear), 9, "popups[0].center_m is required");
  check_error(popup(center + appear), 9, "popups[0].radius_m is required");
  check_error(popup(center + radius), 9, "popups[0].appear_s is required");
  check_error(popup("    center_m: [1, 2, 3]\n" + radius + appear), 10, "popups[0].center_m must be [x, y]");
  check_error(popup(center + "    radius_m: 0\n" + appear), 11, "popups[0].radius_m must be a finite number > 0");
  check_error(popup(center + radius + "    appear_s: -1\n"), 12,
              "popups[0].appear_s must be a finite number >= 0 (seconds after take-off), got -1");
  check_error(popup(center + radius + "    appear_s: .nan\n"), 12, "got .nan");
  check_error(popup(center + radius + appear + "  - name: p1\n" + center + radius + appear), 13,
              "popups[1].name 'p1' is already used by popups[0].name");
}

TEST_CASE("uav overrides", "[scenario]") {
  check_error(kBase + "uav: [1, 2]\n", 8, "uav must be a mapping of parameter name to number, got a list of 2 items");
  check_error(kBase + "uav:\n  max_speed_mps: fast\n", 9, "uav.max_speed_mps must be a finite number, got fast");
  check_error(kBase + "uav:\n  max_speed_mps: .inf\n", 9, "got .inf");
  check_error(kBase + "uav:\n  a: 1\n  a: 2\n", 10, "duplicate key 'a' in uav (first given on line 9)");
  check_error(kBase + "uav:\n  [a]: 1\n", 9, "uav keys must be parameter names");
}

TEST_CASE("true_vehicle: the simulated vehicle's limits over the believed ones, each error at its line", "[scenario]") {
  check_error(kBase + "true_vehicle: 3\n", 8, "true_vehicle must be a mapping of parameter name to number");
  check_error(kBase + "true_vehicle:\n  omega_max_degps: x\n", 9, "true_vehicle.omega_max_degps must be a finite number, got x");
  const Scenario s = parse_ok(kBase + "true_vehicle:\n  omega_max_degps: 16\n  decel_mps2: 6\n");
  REQUIRE(s.true_vehicle.size() == 2);
  const VehicleLimits believed;
  const auto truth = true_vehicle_limits(s, believed);
  REQUIRE(truth.ok());
  CHECK(truth->omega_max_radps == Approx(deg_to_rad(16.0)));
  CHECK(truth->decel_mps2 == 6.0);
  CHECK(truth->v_max_mps == believed.v_max_mps);  // the rest is the believed vehicle's
  // None given: the believed vehicle itself.
  const auto same = true_vehicle_limits(parse_ok(kBase), believed);
  REQUIRE(same.ok());
  CHECK(same->omega_max_radps == believed.omega_max_radps);
  // Names, ranges and rules are the vehicle limits' (uav:'s keys), blamed on their line.
  const auto bad = [&](const std::string& tv, int line, const std::string& fragment) {
    const auto r = true_vehicle_limits(parse_ok(kBase + tv), believed);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().where == "t.yaml:" + std::to_string(line));
    CHECK_THAT(r.error().what, Catch::Matchers::Contains(fragment));
  };
  bad("true_vehicle:\n  max_speed: 3\n", 9, "unknown true_vehicle parameter 'max_speed'");
  bad("true_vehicle:\n  omega_max_degps: -1\n", 9, "true_vehicle.omega_max_degps");
  bad("true_vehicle:\n  v_min_mps: 60\n", 9, "true_vehicle.v_min_mps");
  // Written back out (a MissionRequest carries the text) and read again: the same.
  const Scenario back = parse_ok(to_yaml(s));
  REQUIRE(back.true_vehicle.size() == 2);
  CHECK(back.true_vehicle[0].key == "omega_max_degps");
  CHECK(back.true_vehicle[1].value == 6.0);
}

// Robustness: whatever bytes a file holds, parsing returns a scenario or an Error of the form
// "<source>:LINE: what" with a line inside the file, and never crashes or throws. The inputs are
// seeded mutations (byte flips, deletions, duplications, truncations) of a library scenario.
TEST_CASE("mutated scenario files give a scenario or a FILE:LINE error, never a crash", "[scenario]") {
  std::filesystem::path root = ".";
  if (const char* src = std::getenv("HEXNAV_SOURCE_DIR")) root = src;
  std::ifstream in(root / "sim" / "scenarios" / "terrain-20.yaml");
  REQUIRE(in);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string original = buffer.str();
  const std::string alphabet = "0123456789-.:,[]{}#| \n\tabcxyz'\"!&*%@";
  hexnav::Rng rng(2026);
  int ok = 0;
  int errors = 0;
  for (int k = 0; k < 1500; ++k) {
    std::string text = original;
    const int edits = 1 + rng.below(4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const auto at = static_cast<std::size_t>(rng.below(static_cast<int>(text.size())));
      switch (rng.below(4)) {
        case 0: text[at] = alphabet[static_cast<std::size_t>(rng.below(static_cast<int>(alphabet.size())))]; break;
        case 1: text.erase(at, static_cast<std::size_t>(1 + rng.below(8))); break;
        case 2: text.insert(at, text.substr(at, static_cast<std::size_t>(1 + rng.below(40)))); break;
        default: text.resize(at); break;
      }
    }
    const auto lines = 1 + std::count(text.begin(), text.end(), '\n');
    if (std::getenv("HEXNAV_MUTATION_TRACE")) std::fprintf(stderr, "mutation %d\n", k);
    const auto r = hexnav::parse_scenario(text, "m.yaml");
    if (r.ok()) {
      ++ok;
      continue;
    }
    ++errors;
    const std::string& where = r.error().where;
    INFO("mutation " << k << ": " << r.error().to_string());
    REQUIRE(where.rfind("m.yaml:", 0) == 0);
    const int line = std::stoi(where.substr(7));
    CHECK(line >= 1);
    CHECK(line <= lines + 1);
    CHECK_FALSE(r.error().what.empty());
  }
  CHECK(errors > 0);
  CHECK(ok > 0);  // some mutations only touch comments or values that stay valid
}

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
