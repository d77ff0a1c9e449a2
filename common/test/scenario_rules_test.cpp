// The scenario format's rules, each with the FILE:LINE error it must give, and mutated files.
#include "scenario_test_support.hpp"
#include "hexnav/common/scenario_file.hpp"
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
using namespace hexnav::scenario_test;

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
