// The hexnav CLI as a user runs it: plan, its flags and errors, generate, the experiment grid,
// import and export. Flights are in cli_fly_test.cpp, the paper's readings and tables in
// cli_experiment_test.cpp.
#include "cli_test_support.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <catch2/catch.hpp>

using namespace hexnav::cli_test;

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
