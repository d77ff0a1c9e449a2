#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hexnav/common/path.hpp"
#include "hexnav/common/scenario.hpp"
#include "process.hpp"

namespace hexnav::test {

struct ProcessResult {
  int status = -1;  // exit status, or 128 + the signal that ended it
  std::string out;
  std::string err;
};

// Runs the hexnav binary with these arguments to its end (hexnav::ChildProcess: argv, no shell,
// stdin from /dev/null), stdout and stderr captured through files apart.
ProcessResult run_hexnav(const std::vector<std::string>& args) {
  TempDir io;
  ChildProcess::Options o;
  o.args = args;
  o.out = io / "stdout";
  o.err = io / "stderr";
  ChildProcess child(HEXNAV_CLI_PATH, o);
  ProcessResult r;
  r.status = child.wait();
  r.out = read_text(io / "stdout");
  r.err = read_text(io / "stderr");
  return r;
}

std::filesystem::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? std::filesystem::path(s) : std::filesystem::current_path();
}

std::filesystem::path library_scenario(const std::string& name) {
  return source_dir() / "sim" / "scenarios" / (name + ".yaml");
}

}  // namespace hexnav::test

namespace {

using hexnav::test::library_scenario;
using hexnav::test::run_hexnav;
using hexnav::test::TempDir;
using nlohmann::json;

std::vector<hexnav::Cell> cells_of(const json& a) {
  std::vector<hexnav::Cell> cells;
  for (const auto& c : a) cells.push_back({c.at(0).get<int>(), c.at(1).get<int>()});
  return cells;
}

void check_run_fields(const json& r) {
  for (const char* key : {"seed", "cost", "length_km", "threat_cost", "turns", "cells", "key_nodes", "best_iteration",
                          "convergence", "runtime_ms"}) {
    INFO(key);
    CHECK(r.contains(key));
  }
}

// A small scenario written into dir, with `edit` applied to the base text.
constexpr const char* kBase =
    "name: base\n"                // 1
    "grid:\n"                     // 2
    "  layout: hex\n"             // 3
    "  rows: 5\n"                 // 4
    "  cols: 6\n"                 // 5
    "  spacing_m: 1000\n"         // 6
    "  map: |\n"                  // 7
    "    ......\n"                // 8  row 4
    "    ......\n"                // 9  row 3
    "    ..#...\n"                // 10 row 2
    "    ......\n"                // 11 row 1
    "    ......\n"                // 12 row 0
    "start: [0, 0]\n"             // 13
    "goal: [4, 5]\n";             // 14

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}

}  // namespace

TEST_CASE("hexnav plan writes the JSON of the spec with consistent values", "[cli]") {
  TempDir dir;
  const auto scenario = library_scenario("terrain-20");
  const auto json_file = dir / "plan.json";
  const auto svg_file = dir / "plan.svg";
  const auto r = run_hexnav({"plan", scenario.string(), "--runs", "3", "--seed", "5", "--iterations", "15",
                             "--json", json_file.string(), "--svg", svg_file.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("exact optimum") != std::string::npos);
  CHECK(r.out.find("summary") != std::string::npos);

  const auto loaded = hexnav::load_scenario(scenario);
  REQUIRE(loaded.ok());
  const hexnav::Scenario& sc = *loaded;
  const json j = json::parse(hexnav::test::read_text(json_file));
  CHECK(j.at("scenario") == sc.name);
  CHECK(j.at("algorithm") == "icaco");
  REQUIRE(j.at("runs").size() == 3);
  std::vector<double> costs;
  int turns = 0;
  const double optimum = j.at("optimum").at("cost").get<double>();
  int hits = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const json& run = j.at("runs").at(k);
    check_run_fields(run);
    CHECK(run.at("seed").get<int>() == 5 + static_cast<int>(k));
    REQUIRE(run.at("cost").is_number());
    const double cost = run.at("cost").get<double>();
    const double length = run.at("length_km").get<double>();
    const double threat = run.at("threat_cost").get<double>();
    CHECK(cost == Approx(sc.weights.k1 * threat + sc.weights.k2 * length).epsilon(1e-9));
    const auto cells = cells_of(run.at("cells"));
    REQUIRE(!cells.empty());
    CHECK(cells.front() == sc.start);
    CHECK(cells.back() == sc.goal);
    CHECK(hexnav::validate_path(sc.map, cells, sc.start, sc.goal).ok());
    // The reported numbers are those of the cells through their centres.
    const auto m = hexnav::path_metrics(sc.map, sc.cost_model(), cells);
    CHECK(cost == Approx(m.cost.cost).epsilon(1e-9));
    CHECK(length == Approx(m.cost.length_km).epsilon(1e-9));
    CHECK(run.at("turns").get<int>() == m.turns);
    CHECK(cells_of(run.at("key_nodes")) == hexnav::key_nodes(sc.map.grid(), cells));
    CHECK(run.at("convergence").size() == 15);
    CHECK(run.at("best_iteration").get<int>() >= 1);
    CHECK(run.at("best_iteration").get<int>() <= 15);
    CHECK(run.at("runtime_ms").get<double>() >= 0.0);
    CHECK(cost >= optimum - 1e-9);
    costs.push_back(cost);
    turns += m.turns;
    if (std::abs(cost - optimum) <= 1e-9 * optimum) ++hits;
  }
  const auto opt_cells = cells_of(j.at("optimum").at("cells"));
  CHECK(hexnav::validate_path(sc.map, opt_cells, sc.start, sc.goal).ok());
  CHECK(optimum == Approx(hexnav::path_metrics(sc.map, sc.cost_model(), opt_cells).cost.cost).epsilon(1e-9));

  const json& s = j.at("summary");
  const double mean = (costs[0] + costs[1] + costs[2]) / 3.0;
  double var = 0.0;
  for (double c : costs) var += (c - mean) * (c - mean);
  var /= 2.0;  // sample variance, n - 1
  CHECK(s.at("mean").get<double>() == Approx(mean));
  CHECK(s.at("variance").get<double>() == Approx(var).margin(1e-9));
  CHECK(s.at("optimum_hits").get<int>() == hits);
  CHECK(s.at("mean_turns").get<double>() == Approx(turns / 3.0));

  const std::string svg = hexnav::test::read_text(svg_file);
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("class=\"path\"") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
}

TEST_CASE("hexnav plan --deadline-ms: a deadline no ant can meet answers the exact path, as a replan does", "[cli]") {
  TempDir dir;
  const auto json_file = dir / "plan.json";
  // 1 ns: every run stops before its first iteration.
  const auto r = run_hexnav({"plan", library_scenario("random-100").string(), "--runs", "2", "--deadline-ms", "0.000001",
                             "--json", json_file.string()});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("2 of 2 runs stopped by it (0 with their best path so far, 2 before any ant reached the goal: the "
                   "exact path") != std::string::npos);
  CHECK(r.out.find("2/2 runs found a path") != std::string::npos);
  const json j = json::parse(hexnav::test::read_text(json_file));
  const double optimum = j.at("optimum").at("cost").get<double>();
  for (const json& run : j.at("runs")) {
    CHECK(run.at("status") == "deadline_exceeded");
    REQUIRE(run.at("cost").is_number());
    CHECK(run.at("cost").get<double>() == optimum);
    CHECK(run.at("iterations").get<int>() == 0);
  }
}

TEST_CASE("hexnav plan --algo exact gives the optimum, caco runs too", "[cli]") {
  TempDir dir;
  const auto json_file = dir / "exact.json";
  const auto r = run_hexnav({"plan", library_scenario("u-trap-20").string(), "--algo", "exact", "--runs", "2",
                             "--json", json_file.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json j = json::parse(hexnav::test::read_text(json_file));
  CHECK(j.at("algorithm") == "exact");
  for (const auto& run : j.at("runs")) {
    CHECK(run.at("cost").get<double>() == Approx(j.at("optimum").at("cost").get<double>()).epsilon(1e-12));
    CHECK(run.at("cells") == j.at("optimum").at("cells"));
  }
  CHECK(j.at("summary").at("optimum_hits") == 2);
  CHECK(j.at("summary").at("variance").get<double>() == Approx(0.0).margin(1e-12));

  const auto c = run_hexnav({"plan", library_scenario("u-trap-20-square8").string(), "--algo", "caco",
                             "--iterations", "5", "--json", (dir / "caco.json").string()});
  INFO(c.err);
  CHECK(c.status == 0);
  const json cj = json::parse(hexnav::test::read_text(dir / "caco.json"));
  CHECK(cj.at("algorithm") == "caco");
  CHECK(cj.at("runs").at(0).at("seed") == 1);
}

TEST_CASE("scenario errors exit 2 with FILE:LINE and write no output", "[cli]") {
  struct Case {
    const char* name;
    std::string text;
    int line;
    const char* words;
  };
  const std::string base = kBase;
  const std::vector<Case> cases{
      {"unknown_key", replace_once(base, "start: [0, 0]\n", "colour: red\nstart: [0, 0]\n"), 13, "colour"},
      {"bad_rows", replace_once(base, "  rows: 5\n", "  rows: 1\n"), 4, "rows"},
      {"start_on_obstacle", replace_once(base, "start: [0, 0]", "start: [2, 2]"), 13, "obstacle"},
      {"unreachable_goal",
       // The goal (top-right) walled in by obstacles on its three neighbours.
       replace_once(base, "    ......\n    ......\n    ..#...", "    ....#.\n    ....##\n    ......"),
       14, "reach"},
      {"picture_size", replace_once(base, "    ..#...\n", ""), 7, "lines"},
      {"yaml_syntax", replace_once(base, "goal: [4, 5]", "goal: [4, 5]]"), 14, "YAML"},
      {"yaml_syntax_top", replace_once(base, "name: base", "name: base: x"), 1, "YAML"},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      TempDir dir;
      const auto file = dir / (std::string(c.name) + ".yaml");
      std::ofstream(file) << c.text;
      const auto json_file = dir / "out.json";
      const auto svg_file = dir / "out.svg";
      const auto r = run_hexnav({"plan", file.string(), "--algo", "exact", "--json", json_file.string(), "--svg",
                                 svg_file.string()});
      INFO(r.err);
      CHECK(r.status == 2);
      const std::string prefix = file.string() + ":" + std::to_string(c.line) + ": ";
      CHECK(r.err.rfind(prefix, 0) == 0);
      CHECK(r.err.find(c.words) != std::string::npos);
      CHECK_FALSE(std::filesystem::exists(json_file));
      CHECK_FALSE(std::filesystem::exists(svg_file));
      CHECK(r.out.empty());
      // No temporary file left behind either.
      CHECK(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator{}) == 1);
    }
  }
}

TEST_CASE("bad flags exit 2 with a message", "[cli]") {
  TempDir dir;
  const std::string sc = library_scenario("u-trap-20").string();
  const std::vector<std::vector<std::string>> cases{
      {},
      {"bogus-command"},
      {"plan"},
      {"plan", sc, "--algo", "astar"},
      {"plan", sc, "--runs", "0"},
      {"plan", sc, "--runs", "-3"},
      {"plan", sc, "--seed", "abc"},
      {"plan", sc, "--preset", "fast"},
      {"plan", sc, "--threads", "0"},
      {"plan", sc, "--iterations", "0"},
      {"plan", sc, "--deadline-ms", "nan"},  // CLI::Range alone let NaN through
      {"plan", sc, "--deadline-ms", "-1"},
      {"plan", sc, "--bogus"},
      {"plan", sc, "--json", (dir / "no-such-dir" / "x.json").string()},
      {"plan", (dir / "missing.yaml").string()},
      {"experiment", "fig42"},
      {"generate", "--rows", "10"},
      {"generate", "--rows", "10", "--cols", "10", "--seed", "1", "--obstacle-density", "0.9"},
      {"generate", "--rows", "1", "--cols", "10", "--seed", "1"},
      {"generate", "--rows", "10", "--cols", "10", "--seed", "1", "--layout", "tri"},
  };
  for (const auto& args : cases) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    INFO("hexnav " << joined);
    const auto r = run_hexnav(args);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(!r.err.empty());
  }
  CHECK(run_hexnav({"--help"}).status == 0);
  CHECK(run_hexnav({"plan", "--help"}).status == 0);
}

TEST_CASE("hexnav generate writes a scenario that loads and plans", "[cli]") {
  TempDir dir;
  const auto file = dir / "gen.yaml";
  const auto r = run_hexnav({"generate", "--rows", "14", "--cols", "17", "--seed", "7", "--threats", "2",
                             "--obstacle-density", "0.15", "--spacing-m", "500", "-o", file.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto s = hexnav::load_scenario(file);
  INFO((s.ok() ? std::string() : s.error().to_string()));
  REQUIRE(s.ok());
  CHECK(s->map.grid().rows() == 14);
  CHECK(s->map.grid().cols() == 17);
  CHECK(s->map.grid().spacing_m() == 500.0);
  CHECK(s->threats.size() == 2);

  // Standard output gives the same text, byte for byte.
  const auto again = run_hexnav({"generate", "--rows", "14", "--cols", "17", "--seed", "7", "--threats", "2",
                                 "--obstacle-density", "0.15", "--spacing-m", "500"});
  CHECK(again.status == 0);
  CHECK(again.out == hexnav::test::read_text(file));

  const auto p = run_hexnav({"plan", file.string(), "--iterations", "10", "--json", (dir / "p.json").string()});
  INFO(p.err);
  CHECK(p.status == 0);
  CHECK(json::parse(hexnav::test::read_text(dir / "p.json")).at("runs").at(0).at("cost").is_number());

  const auto sq = run_hexnav({"generate", "--rows", "9", "--cols", "9", "--seed", "2", "--layout", "square8", "-o",
                              (dir / "sq.yaml").string()});
  CHECK(sq.status == 0);
  const auto sqs = hexnav::load_scenario(dir / "sq.yaml");
  REQUIRE(sqs.ok());
  CHECK(sqs->map.grid().layout() == hexnav::Layout::square8);
}

TEST_CASE("hexnav experiment grid writes its Markdown and pictures", "[cli]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "grid", "--runs", "2", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "grid.md");
  CHECK(md.find("| grid |") != std::string::npos);
  CHECK(md.find("u-trap-20-square8") != std::string::npos);
  CHECK(r.out.find(md.substr(0, 40)) != std::string::npos);
  CHECK(std::filesystem::exists(dir / "exp" / "grid-u-trap-20.svg"));
  CHECK(std::filesystem::exists(dir / "exp" / "grid-u-trap-20-square8.svg"));
}

TEST_CASE("hexnav fly writes trajectory.csv, summary.json and the pictures, exit 0", "[cli][fly]") {
  TempDir dir;
  const auto r = run_hexnav({"fly", library_scenario("u-trap-20").string(), "--seed", "3", "--out", (dir / "f").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("reached the goal") != std::string::npos);
  const std::string csv = hexnav::test::read_text(dir / "f" / "trajectory.csv");
  CHECK(csv.rfind("t_s,x_m,y_m,heading_rad,v_mps,omega_radps,subpath", 0) == 0);
  const json s = json::parse(hexnav::test::read_text(dir / "f" / "summary.json"));
  CHECK(s.at("reached") == true);
  CHECK(s.at("violations") == 0);
  CHECK(s.at("replans") == 0);
  CHECK(s.at("seed") == 3);
  CHECK(s.at("total_time_s").get<double>() > 0);
  CHECK(s.at("min_clearance_m").get<double>() > 0);
  CHECK(s.at("subpath_times_s").size() + 1 == s.at("plan").at("key_nodes").size());
  for (const char* f : {"flight.svg", "speed.svg", "turn_rate.svg"}) {
    INFO(f);
    CHECK(std::filesystem::file_size(dir / "f" / f) > 1000);
  }
}

TEST_CASE("hexnav fly: a flight that cannot reach the goal exits 1 and still writes its record", "[cli][fly]") {
  TempDir dir;
  // A pop-up over the goal, appearing early: no path, the executive holds.
  std::string text = kBase;
  text += "popups:\n  - name: on-goal\n    center_m: [5500, 3464]\n    radius_m: 900\n    appear_s: 5\n";
  std::ofstream(dir / "s.yaml") << text;
  const auto r = run_hexnav({"fly", (dir / "s.yaml").string(), "--out", (dir / "f").string()});
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  const json s = json::parse(hexnav::test::read_text(dir / "f" / "summary.json"));
  CHECK(s.at("reached") == false);
  CHECK(s.at("violations") == 0);
  CHECK(s.at("end_mode") == "holding");
  CHECK(s.at("end_reason").get<std::string>().find("no_path") != std::string::npos);
}

TEST_CASE("hexnav fly: bad uav parameters and bad flags exit 2 naming the problem, writing nothing", "[cli][fly]") {
  TempDir dir;
  std::ofstream(dir / "s.yaml") << std::string(kBase) + "uav:\n  v_max_mps: 40\n  turn_rate: 3\n";
  const auto r = run_hexnav({"fly", (dir / "s.yaml").string(), "--out", (dir / "f").string()});
  CHECK(r.status == 2);
  CHECK(r.err.find("s.yaml:17: unknown uav parameter 'turn_rate'") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "f"));

  std::ofstream(dir / "t.yaml") << std::string(kBase) + "uav:\n  v_min_mps: 60\n";
  const auto t = run_hexnav({"fly", (dir / "t.yaml").string(), "--out", (dir / "g").string()});
  CHECK(t.status == 2);
  CHECK(t.err.find("t.yaml:16: uav.v_min_mps") != std::string::npos);

  const auto bad_planner = run_hexnav({"fly", library_scenario("u-trap-20").string(), "--planner", "astar"});
  CHECK(bad_planner.status == 2);
  std::ofstream(dir / "file") << "x";
  const auto not_dir = run_hexnav({"fly", library_scenario("u-trap-20").string(), "--out", (dir / "file").string()});
  CHECK(not_dir.status == 2);
  CHECK(not_dir.err.find("not a directory") != std::string::npos);
}

TEST_CASE("hexnav plan --reading and --world: the reading is run and named, a bad one exits 2", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"plan", library_scenario("terrain-20").string(), "--reading", "paper-d1-degrees",
                             "--iterations", "5", "--json", (dir / "r.json").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  // The settings in the ICACO table's names: those the reading changes from the paper preset.
  CHECK(r.out.find("ants 51 (free/6); goal_distance_power 1, turn_angle_in_degrees on)") != std::string::npos);
  CHECK(r.out.find("algorithm icaco (reading paper-d1-degrees, ") != std::string::npos);  // not "preset default"
  const json j = json::parse(hexnav::test::read_text(dir / "r.json"));
  CHECK(j.at("reading") == "paper-d1-degrees");

  const auto c = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "caco", "--reading",
                             "caco-paper-die", "--iterations", "3"});
  INFO(c.err);
  CHECK(c.out.find("ants 55; eta_to_goal off, backtrack off)") != std::string::npos);
  CHECK(c.out.find("algorithm caco (reading caco-paper-die, ") != std::string::npos);
  // Without a reading CACO is hexnav's baseline (eta to the goal), not "the paper's settings".
  const auto b = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "caco", "--iterations", "3"});
  INFO(b.err);
  CHECK(b.out.find("algorithm caco (caco baseline, 3 iterations; ") != std::string::npos);
  CHECK(b.out.find("alpha 1, beta 7, rho 0.3, q 1, ants 50)") != std::string::npos);  // eta to the goal: the table's default
  CHECK(b.out.find("eta_to_goal") == std::string::npos);

  const auto bad = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "caco", "--reading", "paper"});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("not a reading of caco") != std::string::npos);
  CHECK(bad.err.find("caco-paper-die") != std::string::npos);

  // The paper's world blocks the threat cores: the exact optimum cannot get cheaper, and its
  // cells avoid every cell the world blocked.
  const auto h = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "exact", "--json",
                             (dir / "h.json").string()});
  const auto p = run_hexnav({"plan", library_scenario("terrain-20").string(), "--algo", "exact", "--world", "paper",
                             "--json", (dir / "p.json").string()});
  REQUIRE(h.status == 0);
  REQUIRE(p.status == 0);
  const double fh = json::parse(hexnav::test::read_text(dir / "h.json")).at("optimum").at("cost").get<double>();
  const double fp = json::parse(hexnav::test::read_text(dir / "p.json")).at("optimum").at("cost").get<double>();
  CHECK(fp >= fh - 1e-9);
  const auto free_cells = [](const std::string& out) {
    const auto at = out.find(" free cells");
    REQUIRE(at != std::string::npos);
    auto from = out.rfind(' ', at - 1);
    return std::stoi(out.substr(from + 1, at - from - 1));
  };
  CHECK(free_cells(p.out) < free_cells(h.out));
}

TEST_CASE("hexnav experiment readings writes Table 3 per reading and the verdicts", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "readings", "--runs", "1", "--jobs", "1", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "readings.md");
  for (const char* row : {"| ICACO paper |", "| ICACO paper-sigma |", "| ICACO paper-degrees |", "| ICACO paper-d1 |",
                          "| ICACO paper-die |", "| caco |", "| caco-paper |", "| caco-paper-die |"}) {
    INFO(row);
    CHECK(md.find(row) != std::string::npos);
  }
  CHECK(md.find("## paper world, 30 x 30") != std::string::npos);
  CHECK(md.find("## paper terms, 20 x 20") != std::string::npos);
  CHECK(md.find("## Verdict, claim by claim") != std::string::npos);
  CHECK(md.find("| Fig. 8: CACO fails to plan a feasible path (30 x 30) |") != std::string::npos);
  CHECK(md.find("| ICACO makes fewer turns than CACO (Table 3) |") != std::string::npos);
}

TEST_CASE("hexnav experiment paper-terms runs 20 qualifying maps per size and writes the distribution", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "paper-terms", "--runs", "1", "--jobs", "2", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "paper-terms.md");
  for (const char* h : {"## 20 x 20", "## 30 x 30", "## Distribution"}) {
    INFO(h);
    CHECK(md.find(h) != std::string::npos);
  }
  // 20 maps per size, each named by its generator seed, each a row of its size's table.
  std::size_t rows = 0;
  for (std::size_t at = md.find("| `paper-terms-"); at != std::string::npos; at = md.find("| `paper-terms-", at + 1)) ++rows;
  CHECK(rows == 40);
  CHECK(md.find("| 30 x 30 | paper |") != std::string::npos);
  CHECK(md.find("| 20 x 20 | default (tuned) |") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "exp" / "paper-terms-20.svg"));
  CHECK(std::filesystem::exists(dir / "exp" / "paper-terms-30.svg"));
}

TEST_CASE("hexnav experiment sweeps writes the phi, psi, sigma, ants and 50 x 50 tables", "[cli][readings]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "sweeps", "--runs", "1", "--jobs", "1", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "sweeps.md");
  for (const char* h : {"## phi:", "## psi:", "## sigma:", "## ants:", "## 50 x 50"}) {
    INFO(h);
    CHECK(md.find(h) != std::string::npos);
  }
  CHECK(md.find("| ICACO paper, 355 ants (Table 2) |") != std::string::npos);
  CHECK(md.find("| `terrain-30` | default | 1/6 (113) |") != std::string::npos);
}

TEST_CASE("hexnav experiment table4 writes the table, the pictures and the flown scenarios", "[cli][fly]") {
  TempDir dir;
  const auto r = run_hexnav({"experiment", "table4", "--out", (dir / "exp").string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string md = hexnav::test::read_text(dir / "exp" / "table4.md");
  CHECK(md.find("| default | 20x20 | 3 |") != std::string::npos);
  CHECK(md.find("| default | 30x30 | 0 |") != std::string::npos);
  // Table 2's preset flies beside the default (the paper says it flew Table 2).
  CHECK(md.find("| paper (Table 2) | 30x30 | 3 |") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "exp" / "table4-paper-terrain-30-popups-3.svg"));
  CHECK(md.find("paper cost") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "exp" / "table4-terrain-30-popups-3.svg"));
  CHECK(std::filesystem::exists(dir / "exp" / "table4-terrain-30-popups-3-speed.svg"));
  // The scenario files written beside the table load, with their pop-ups.
  const auto s = hexnav::load_scenario(dir / "exp" / "table4-terrain-20-popups-2.yaml");
  REQUIRE(s.ok());
  CHECK(s->popups.size() == 2);
  // IDWA vs DWA on the same flights: plain DWA (no braking limit), DWA heading to the final goal
  // (eq. 16's heading, the paper's named change) and classic DWA (both), every scale and row.
  for (const char* row : {"| default, plain DWA | 20x20 | 3 |", "| default, DWA heading to goal | 20x20 | 0 |",
                          "| default, DWA heading to goal | 30x30 | 3 |", "| default, classic DWA | 20x20 | 1 |",
                          "| default, classic DWA | 30x30 | 3 |"}) {
    INFO(row);
    // Once in the paper's columns, once beyond them.
    const auto first = md.find(row);
    REQUIRE(first != std::string::npos);
    CHECK(md.find(row, first + 1) != std::string::npos);
  }
  // The variant is in the scenario file flown, so `hexnav fly` on it flies the same DWA.
  const auto uav_value = [](const hexnav::Scenario& sc, const std::string& key) -> std::optional<double> {
    for (const hexnav::UavOverride& o : sc.uav) {
      if (o.key == key) return o.value;
    }
    return std::nullopt;
  };
  const auto goal = hexnav::load_scenario(dir / "exp" / "table4-dwa-goal-terrain-30-popups-2.yaml");
  REQUIRE(goal.ok());
  CHECK(uav_value(*goal, "heading_to_goal") == 1.0);
  CHECK_FALSE(uav_value(*goal, "braking_limit").has_value());
  const auto classic = hexnav::load_scenario(dir / "exp" / "table4-classic-dwa-terrain-20-popups-3.yaml");
  REQUIRE(classic.ok());
  CHECK(uav_value(*classic, "heading_to_goal") == 1.0);
  CHECK(uav_value(*classic, "braking_limit") == 0.0);
  const auto plain = hexnav::load_scenario(dir / "exp" / "table4-dwa-terrain-20-popups-0.yaml");
  REQUIRE(plain.ok());
  CHECK(uav_value(*plain, "braking_limit") == 0.0);
  CHECK_FALSE(uav_value(*s, "heading_to_goal").has_value());
}

TEST_CASE("hexnav import plan: one warning line, a bad plan exits 2 naming the JSON path, export needs an origin", "[cli][geo]") {
  TempDir dir;
  const auto plan = hexnav::test::source_dir() / "sim" / "scenarios" / "geo-duebendorf.plan";
  const auto out = dir / "area.yaml";
  auto r = run_hexnav({"import", "plan", plan.string(), "--spacing", "100", "--out", out.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(r.err.rfind("hexnav import plan: warning: not used: mission.items[0] takeoff (command 22), ", 0) == 0);
  const auto s = hexnav::load_scenario(out);
  REQUIRE(s.ok());
  CHECK(s->name == "area");
  CHECK(s->origin.has_value());

  // A waypoint whose params lost their latitude: exit 2, the path named, no file.
  std::string text = hexnav::test::read_text(plan);
  text = replace_once(text, "\"params\": [0, 0, 0, null, 47.40600, 8.66500, 80]", "\"params\": [0, 0, 0, null, null, 8.66500, 80]");
  const auto bad = dir / "bad.plan";
  std::ofstream(bad) << text;
  const auto bad_out = dir / "bad.yaml";
  r = run_hexnav({"import", "plan", bad.string(), "--spacing", "100", "--out", bad_out.string()});
  CHECK(r.status == 2);
  CHECK(r.err == bad.string() + ": mission.items[3].params[4]: must be the waypoint's latitude in degrees, got null\n");
  CHECK_FALSE(std::filesystem::exists(bad_out));
  r = run_hexnav({"import", "plan", plan.string(), "--out", bad_out.string()});
  CHECK(r.status == 2);  // --spacing is required

  // export: the plan of a scenario with an origin; a scenario without one is refused.
  const auto exp = dir / "export";
  r = run_hexnav({"export", out.string(), "--out", exp.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* f : {"plan.plan", "mission.geojson", "mission.kml"}) CHECK(std::filesystem::exists(exp / f));
  const auto plain = dir / "plain.yaml";
  std::ofstream(plain) << kBase;
  r = run_hexnav({"export", plain.string(), "--out", (dir / "x").string()});
  CHECK(r.status == 2);
  CHECK(r.err.find("the scenario has no origin:") != std::string::npos);
}
