#include <catch2/catch.hpp>

#include <algorithm>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "hexnav/common/path.hpp"
#include "hexnav/common/scenario_file.hpp"
#include "hexnav/mission_planner/exact.hpp"
#include "cli_test_support.hpp"
#include "process.hpp"


namespace {

std::vector<std::filesystem::path> library_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(hexnav::test::source_dir() / "sim" / "scenarios")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("every library scenario loads, is reachable and has an exact optimum", "[library]") {
  const auto files = library_files();
  // The experiments and docs name these; the library must keep them.
  for (const char* name : {"u-trap-20", "u-trap-20-square8", "terrain-20", "terrain-30", "random-50", "random-100",
                           "random-300"}) {
    INFO(name);
    CHECK(std::any_of(files.begin(), files.end(), [&](const auto& p) { return p.stem() == name; }));
  }
  for (const auto& file : files) {
    INFO(file.string());
    const auto s = hexnav::load_scenario(file);
    INFO((s.ok() ? std::string() : s.error().to_string()));
    REQUIRE(s.ok());
    CHECK(s->name == file.stem().string());
    CHECK(s->map.reachable(s->start, s->goal));
    const hexnav::CostModel model = s->cost_model();
    const hexnav::EdgeCosts costs(s->map, model);
    const hexnav::planner::Problem problem{&s->map, &costs, s->start, s->goal};
    const hexnav::planner::Plan plan = hexnav::planner::plan_exact(problem);
    REQUIRE(plan.status == hexnav::planner::Status::ok);
    CHECK(hexnav::validate_path(s->map, plan.cells, s->start, s->goal).ok());
    CHECK(plan.cost == Approx(hexnav::path_metrics(s->map, model, plan.cells).cost.cost).epsilon(1e-9));
  }
}

TEST_CASE("every library scenario renders as SVG through hexnav plan", "[library]") {
  const auto dir = std::filesystem::temp_directory_path() / ("hexnav-library-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const auto& file : library_files()) {
    INFO(file.string());
    const auto svg = dir / (file.stem().string() + ".svg");
    const auto r = hexnav::test::run_hexnav({"plan", file.string(), "--algo", "exact", "--svg", svg.string()});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const std::string text = hexnav::test::read_text(svg);
    CHECK(text.rfind("<?xml", 0) == 0);
    CHECK(text.find("class=\"obstacles\"") != std::string::npos);
    CHECK(text.find("class=\"path\"") != std::string::npos);
    CHECK(text.find("</svg>") != std::string::npos);
    // A 300 x 300 map stays a file a browser opens without trouble.
    CHECK(text.size() < 4'000'000);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("a library scenario with a QGroundControl plan beside it is that plan imported, byte for byte", "[library][geo]") {
  const auto dir = std::filesystem::temp_directory_path() / ("hexnav-library-plan-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  int plans = 0;
  for (const auto& e : std::filesystem::directory_iterator(hexnav::test::source_dir() / "sim" / "scenarios")) {
    if (e.path().extension() != ".plan") continue;
    ++plans;
    const auto yaml_file = std::filesystem::path(e.path()).replace_extension(".yaml");
    INFO(yaml_file.string());
    const std::string yaml = hexnav::test::read_text(yaml_file);
    // The first line names the command that made it: "... by hexnav import plan --spacing S --layout L (...)".
    const auto at = yaml.find("--spacing ");
    REQUIRE(at != std::string::npos);
    std::istringstream words(yaml.substr(at, yaml.find('\n') - at));
    std::string flag, spacing, layout_flag, layout;
    words >> flag >> spacing >> layout_flag >> layout;
    REQUIRE(layout_flag == "--layout");
    const auto out = dir / yaml_file.filename();
    const auto r = hexnav::test::run_hexnav({"import", "plan", e.path().string(), "--spacing", spacing, "--layout", layout, "--out",
                                             out.string(), "--name", yaml_file.stem().string()});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(hexnav::test::read_text(out) == yaml);
    const auto s = hexnav::load_scenario(yaml_file);
    REQUIRE(s.ok());
    CHECK(s->origin.has_value());
    CHECK_FALSE(s->fences.empty());
  }
  CHECK(plans >= 1);
  std::filesystem::remove_all(dir);
}
