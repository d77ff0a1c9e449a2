#include "hexnav/scengen/generator.hpp"
#include "hexnav/common/scenario_file.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace hexnav;
using hexnav::scengen::GeneratorParams;

namespace {

std::filesystem::path source_dir() {
  if (const char* env = std::getenv("HEXNAV_SOURCE_DIR")) return env;
  // Run by hand, outside ctest: this file is sim/scengen/test/generator_test.cpp.
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().parent_path();
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario generate_ok(const GeneratorParams& p) {
  auto r = scengen::generate(p);
  if (!r.ok()) FAIL(r.error().to_string());
  return std::move(r).value();
}

// The parameters of the committed random-*.yaml files (docs/scenarios.md lists the same).
struct LibraryEntry {
  const char* file;
  GeneratorParams params;
};

std::vector<LibraryEntry> library() {
  std::vector<LibraryEntry> out;
  {
    GeneratorParams p;
    p.name = "random-50";
    p.seed = 50;
    p.rows = p.cols = 50;
    p.obstacle_density = 0.2;
    p.blob_radius_min_cells = 1.5;
    p.blob_radius_max_cells = 4.0;
    p.threat_count = 5;
    p.threat_radius_min_cells = 2.0;
    p.threat_radius_max_cells = 4.0;
    out.push_back({"random-50.yaml", p});
  }
  {
    GeneratorParams p;
    p.name = "random-100";
    p.seed = 100;
    p.rows = p.cols = 100;
    p.obstacle_density = 0.25;
    p.blob_radius_min_cells = 2.0;
    p.blob_radius_max_cells = 6.0;
    p.threat_count = 10;
    p.threat_radius_min_cells = 3.0;
    p.threat_radius_max_cells = 7.0;
    out.push_back({"random-100.yaml", p});
  }
  {
    GeneratorParams p;
    p.name = "random-300";
    p.seed = 300;
    p.rows = p.cols = 300;
    p.obstacle_density = 0.25;
    p.blob_radius_min_cells = 3.0;
    p.blob_radius_max_cells = 12.0;
    p.threat_count = 25;
    p.threat_radius_min_cells = 5.0;
    p.threat_radius_max_cells = 15.0;
    out.push_back({"random-300.yaml", p});
  }
  return out;
}

// Mean, over obstacle cells, of the fraction of their in-grid neighbours that are obstacles:
// about the density for salt-and-pepper noise, much higher for blobs.
double obstacle_clustering(const Map& map) {
  const Grid& g = map.grid();
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < g.cell_count(); ++i) {
    if (map.is_free(i)) continue;
    int neighbours = 0;
    int blocked = 0;
    for (int d = 0; d < g.direction_count(); ++d) {
      if (const auto n = g.neighbor(g.cell(i), d)) {
        ++neighbours;
        blocked += map.is_free(*n) ? 0 : 1;
      }
    }
    sum += static_cast<double>(blocked) / neighbours;
    ++count;
  }
  return count ? sum / count : 0.0;
}

}  // namespace

TEST_CASE("the same parameters give the same file, another seed another", "[scengen]") {
  GeneratorParams p;
  p.seed = 7;
  p.popup_count = 2;
  const std::string a = to_yaml(generate_ok(p));
  const std::string b = to_yaml(generate_ok(p));
  CHECK(a == b);
  p.seed = 8;
  const std::string c = to_yaml(generate_ok(p));
  CHECK(a != c);
  CHECK_THAT(a, Catch::Matchers::StartsWith("name: random-50x50-s7\n"));
}

TEST_CASE("generated scenarios are valid, reachable and round-trip through YAML", "[scengen]") {
  for (const Layout layout : {Layout::hex, Layout::square8}) {
    for (const double density : {0.0, 0.15, 0.35, 0.6}) {
      for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        GeneratorParams p;
        p.layout = layout;
        p.rows = 20 + static_cast<int>(seed);
        p.cols = 30 - static_cast<int>(seed);
        p.spacing_m = layout == Layout::hex ? 1000.0 : 577.35;
        p.obstacle_density = density;
        p.seed = seed;
        p.threat_count = static_cast<int>(seed % 6);
        p.popup_count = static_cast<int>(seed % 3);
        INFO("layout " << to_string(layout) << " density " << density << " seed " << seed);
        const Scenario s = generate_ok(p);
        const Grid& g = s.map.grid();
        CHECK(g.rows() == p.rows);
        CHECK(g.cols() == p.cols);
        CHECK(s.map.is_free(s.start));
        CHECK(s.map.is_free(s.goal));
        CHECK(s.map.reachable(s.start, s.goal));
        // Corner squares of 10% of the grid (at least one cell).
        CHECK(s.start.row < std::max(1, p.rows / 10));
        CHECK(s.start.col < std::max(1, p.cols / 10));
        CHECK(s.goal.row >= p.rows - std::max(1, p.rows / 10));
        CHECK(s.goal.col >= p.cols - std::max(1, p.cols / 10));
        CHECK(static_cast<int>(s.threats.size()) == p.threat_count);
        CHECK(static_cast<int>(s.popups.size()) == p.popup_count);
        const double blocked = 1.0 - static_cast<double>(s.map.free_count()) / g.cell_count();
        if (density == 0.0) CHECK(blocked == 0.0);
        CHECK(blocked <= density + 0.12);
        for (const auto& z : s.threats) {
          CHECK(z.radius_m >= p.threat_radius_min_cells * p.spacing_m - 1.0);
          CHECK(z.radius_m <= p.threat_radius_max_cells * p.spacing_m + 1.0);
          CHECK(z.cost_per_km.expected_value() >= 0.0);
        }
        for (const auto& pop : s.popups) {
          CHECK(pop.appear_s >= p.popup_appear_min_s);
          CHECK(pop.appear_s <= p.popup_appear_max_s);
        }
        const std::string text = to_yaml(s);
        const auto back = parse_scenario(text, "generated.yaml");
        if (!back.ok()) FAIL(back.error().to_string());
        CHECK(to_yaml(*back) == text);
      }
    }
  }
}

TEST_CASE("terrain comes in blobs near the requested density", "[scengen]") {
  GeneratorParams p;
  p.rows = p.cols = 60;
  p.obstacle_density = 0.25;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    p.seed = seed;
    const Scenario s = generate_ok(p);
    const double blocked = 1.0 - static_cast<double>(s.map.free_count()) / s.map.grid().cell_count();
    INFO("seed " << seed << " blocked " << blocked);
    CHECK(blocked >= 0.2);
    CHECK(blocked <= 0.33);
    CHECK(obstacle_clustering(s.map) > 0.6);  // salt-and-pepper would give ~0.25
  }
}

TEST_CASE("threat zones mix the distribution kinds and avoid start and goal", "[scengen]") {
  GeneratorParams p;
  p.threat_count = 10;
  p.seed = 3;
  const Scenario s = generate_ok(p);
  std::set<DistKind> kinds;
  for (const auto& z : s.threats) {
    kinds.insert(z.cost_per_km.kind());
    CHECK(distance(z.center_m, s.map.grid().center(s.start)) > z.radius_m);
    CHECK(distance(z.center_m, s.map.grid().center(s.goal)) > z.radius_m);
    const double e = z.cost_per_km.expected_value();
    CHECK(e >= p.threat_cost_min - 0.05);
    CHECK(e <= p.threat_cost_max + 0.05);
  }
  CHECK(kinds.size() == 5);
}

TEST_CASE("tiny and extreme grids still give valid scenarios", "[scengen]") {
  GeneratorParams p;
  p.rows = 2;
  p.cols = 2;
  p.obstacle_density = 0.6;
  p.threat_count = 2;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    p.seed = seed;
    const Scenario s = generate_ok(p);
    CHECK(s.start != s.goal);
    CHECK(parse_scenario(to_yaml(s), "tiny.yaml").ok());
  }
  p.rows = 3;
  p.cols = 40;
  p.spacing_m = 0.5;
  p.corner_fraction = 0.5;
  const Scenario thin = generate_ok(p);
  CHECK(parse_scenario(to_yaml(thin), "thin.yaml").ok());
}

TEST_CASE("bad generator parameters are rejected by name", "[scengen]") {
  const auto rejected = [](auto change, const char* field) {
    GeneratorParams p;
    change(p);
    const auto r = scengen::generate(p);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().where == field);
  };
  rejected([](GeneratorParams& p) { p.name = "bad name"; }, "name");
  rejected([](GeneratorParams& p) { p.rows = 1; }, "rows");
  rejected([](GeneratorParams& p) { p.cols = 5000; }, "cols");
  rejected([](GeneratorParams& p) { p.spacing_m = 0.0; }, "spacing_m");
  rejected([](GeneratorParams& p) { p.obstacle_density = 0.7; }, "obstacle_density");
  rejected([](GeneratorParams& p) { p.obstacle_density = -0.1; }, "obstacle_density");
  rejected([](GeneratorParams& p) { p.blob_radius_min_cells = 5.0; }, "blob_radius_min_cells");
  rejected([](GeneratorParams& p) { p.corner_fraction = 0.0; }, "corner_fraction");
  rejected([](GeneratorParams& p) { p.clear_radius_cells = -1.0; }, "clear_radius_cells");
  rejected([](GeneratorParams& p) { p.threat_count = -1; }, "threat_count");
  rejected([](GeneratorParams& p) { p.threat_radius_max_cells = 1.0; }, "threat_radius_min_cells");
  rejected([](GeneratorParams& p) { p.threat_cost_min = -1.0; }, "threat_cost_min");
  rejected([](GeneratorParams& p) { p.popup_count = -2; }, "popup_count");
  rejected([](GeneratorParams& p) { p.popup_radius_min_cells = 0.0; }, "popup_radius_min_cells");
  rejected([](GeneratorParams& p) { p.popup_appear_max_s = 1.0; }, "popup_appear_min_s");
  rejected([](GeneratorParams& p) { p.k2 = -1.0; }, "k2");
  rejected([](GeneratorParams& p) { p.k1 = 0.0; p.k2 = 0.0; }, "k1");
}

// HEXNAV_WRITE_SCENARIOS=1 rewrites the files instead (after a deliberate generator change).
TEST_CASE("the committed random-*.yaml files are exactly what the generator makes", "[scengen][library]") {
  const auto dir = source_dir() / "sim" / "scenarios";
  const bool write = std::getenv("HEXNAV_WRITE_SCENARIOS") != nullptr;
  for (const auto& entry : library()) {
    INFO(entry.file);
    const std::string text = to_yaml(generate_ok(entry.params));
    if (write) {
      std::ofstream(dir / entry.file, std::ios::binary) << text;
      continue;
    }
    REQUIRE(std::filesystem::exists(dir / entry.file));
    CHECK(read_text(dir / entry.file) == text);
  }
}

TEST_CASE("every scenario of the library loads", "[scengen][library]") {
  const auto dir = source_dir() / "sim" / "scenarios";
  int count = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().extension() != ".yaml") continue;
    INFO(f.path());
    const auto s = load_scenario(f.path());
    if (!s.ok()) FAIL(s.error().to_string());
    CHECK(s->name == f.path().stem().string());  // file name = scenario name
    ++count;
  }
  CHECK(count >= 7);
}
