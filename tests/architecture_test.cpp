// The layering rules of docs/architecture.md, checked on the source tree and the build:
// - algorithm cores (components/*/core) and common/ never include Cyclone, the DDS layer
//   (idl/dds) or an idlc-generated header: a core that did would drag middleware into every
//   planner and test;
// - no target defined under components/, common/ or idl/ links, directly or through others, a
//   target defined under sim/ (the simulator, the CLI and the offline loop sit on top of the
//   flight software, never under it). The build writes its link graph for this
//   (cmake/hexnav_link_graph.cmake);
// - the services that receive a mission (planner, executive) get it as typed MissionRequest
//   fields and never link the scenario file parser (hexnav_scenario_file, yaml-cpp): only the
//   ground station and the CLI read scenario files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "link_graph.hpp"

namespace fs = std::filesystem;

namespace {

fs::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? fs::path(s) : fs::current_path();
}

// The headers idlc makes: one per idl/*.idl.
std::set<std::string> generated_headers() {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(source_dir() / "idl")) {
    if (e.path().extension() == ".idl") out.insert(e.path().stem().string() + ".h");
  }
  return out;
}

std::vector<std::string> offending_includes(const fs::path& root, const fs::path& skip) {
  const std::set<std::string> generated = generated_headers();
  const std::regex include_re(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<std::string> bad;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    const fs::path& p = e.path();
    if (!skip.empty() && p.string().rfind(skip.string(), 0) == 0) continue;
    const std::string ext = p.extension().string();
    if (ext != ".cpp" && ext != ".hpp" && ext != ".h") continue;
    std::ifstream in(p);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string inc = m[1];
      if (inc.rfind("dds/", 0) == 0 || inc.rfind("hexnav/dds/", 0) == 0 || generated.count(inc) != 0)
        bad.push_back(fs::relative(p, source_dir()).string() + ":" + std::to_string(n) + ": " + inc);
    }
  }
  return bad;
}

}  // namespace

TEST_CASE("algorithm cores and common/ never include DDS or generated headers", "[architecture]") {
  REQUIRE(generated_headers().count("vehicle_state.h") == 1);
  std::vector<std::string> bad = offending_includes(source_dir() / "common", {});
  for (const auto& e : fs::directory_iterator(source_dir() / "components")) {
    if (fs::exists(e.path() / "core")) {
      const auto more = offending_includes(e.path() / "core", {});
      bad.insert(bad.end(), more.begin(), more.end());
    }
  }
  INFO([&] {
    std::string s;
    for (const auto& b : bad) s += b + "\n";
    return s;
  }());
  CHECK(bad.empty());
}

TEST_CASE("the include check finds a DDS include where there is one", "[architecture]") {
  // The DDS layer itself includes Cyclone: the scan must see it (a check that can fail).
  CHECK_FALSE(offending_includes(source_dir() / "idl" / "dds", {}).empty());
}

TEST_CASE("every test case name survives CTest discovery", "[architecture]") {
  // catch_discover_tests hands the names to CMake as a list: a ';' or an unbalanced '[' / ']' in
  // one glues it to its neighbours into one CTest entry whose filter matches no test, so those
  // cases would silently never run.
  const std::regex case_re(R"re(TEST_CASE\(\s*"((?:[^"\\]|\\.)*)")re");
  std::vector<std::string> bad;
  for (const char* top : {"common", "components", "idl", "sim", "tests"}) {
    for (const auto& e : fs::recursive_directory_iterator(source_dir() / top)) {
      if (!e.is_regular_file() || e.path().extension() != ".cpp") continue;
      std::ifstream in(e.path());
      std::ostringstream buf;
      buf << in.rdbuf();
      const std::string text = buf.str();
      for (std::sregex_iterator it(text.begin(), text.end(), case_re), end; it != end; ++it) {
        const std::string name = (*it)[1];
        int depth = 0;
        bool ok = name.find(';') == std::string::npos;
        for (char c : name) {
          depth += c == '[' ? 1 : c == ']' ? -1 : 0;
          if (depth < 0) ok = false;
        }
        if (!ok || depth != 0) bad.push_back(fs::relative(e.path(), source_dir()).string() + ": \"" + name + "\"");
      }
    }
  }
  INFO([&] {
    std::string s;
    for (const auto& b : bad) s += b + "\n";
    return s;
  }());
  CHECK(bad.empty());
}

TEST_CASE("no target under components, common or idl links a target under sim", "[architecture]") {
  std::ifstream in(HEXNAV_LINK_GRAPH);
  REQUIRE(in.good());
  const hexnav::test::LinkGraph g = hexnav::test::parse_link_graph(in);
  // The graph is the build's: the layers' main libraries are in it where they are defined.
  REQUIRE(g.count("hexnav_common") == 1);
  CHECK(g.at("hexnav_common").dir == "common");
  REQUIRE(g.count("hexnav_flight") == 1);
  CHECK(g.at("hexnav_flight").dir == "sim/flight");
  REQUIRE(g.count("hexnav_executive_core") == 1);
  const auto bad = hexnav::test::upward_links(g, {"components", "common", "idl"}, {"sim"});
  INFO([&] {
    std::string s;
    for (const auto& b : bad) s += b + "\n";
    return s;
  }());
  CHECK(bad.empty());
}

TEST_CASE("the link check finds a target linking sim directly or through others", "[architecture]") {
  // A check that can fail: a made-up build with an upward edge two steps away, a private
  // ($<LINK_ONLY:...>) one, and edges that are allowed (sim on top of components, imported
  // targets, flags).
  std::istringstream text(
      "core\tcomponents/a/core\tcommon;Threads::Threads\n"
      "adapter\tcomponents/a/dds\tcore;$<LINK_ONLY:helper>;-lm\n"
      "helper\tcommon\tcommon;$<$<CONFIG:Debug>:simlib>\n"
      "common\tcommon\t\n"
      "simlib\tsim/flight\tcore;adapter\n"
      "tool\tsim/cli\tsimlib;adapter\n"
      "suite\ttests\tsimlib;core\n");
  const hexnav::test::LinkGraph g = hexnav::test::parse_link_graph(text);
  REQUIRE(g.size() == 7);
  CHECK(g.at("adapter").links == std::vector<std::string>{"core", "helper", "-lm"});
  CHECK(g.at("helper").links == std::vector<std::string>{"common", "simlib"});
  const auto bad = hexnav::test::upward_links(g, {"components", "common", "idl"}, {"sim"});
  CHECK(bad == std::vector<std::string>{"components/a/dds: adapter -> helper -> simlib (sim/flight)",
                                        "common: helper -> simlib (sim/flight)"});

  // Without the bad edge the same graph passes.
  std::istringstream clean(
      "core\tcomponents/a/core\tcommon\n"
      "common\tcommon\t\n"
      "simlib\tsim/flight\tcore\n"
      "suite\ttests\tsimlib\n");
  const auto g2 = hexnav::test::parse_link_graph(clean);
  CHECK(hexnav::test::upward_links(g2, {"components", "common", "idl"}, {"sim"}).empty());
  // "simulation/" is not "sim/".
  CHECK_FALSE(hexnav::test::under("simulation", "sim"));
  CHECK(hexnav::test::under("sim/hil", "sim"));
}

TEST_CASE("the planner and executive services never link the scenario file parser", "[architecture]") {
  std::ifstream in(HEXNAV_LINK_GRAPH);
  REQUIRE(in.good());
  const hexnav::test::LinkGraph g = hexnav::test::parse_link_graph(in);
  // The parser is its own library, and the tools that read scenario files do link it.
  REQUIRE(g.count("hexnav_scenario_file") == 1);
  CHECK(g.at("hexnav_scenario_file").dir == "common");
  CHECK(hexnav::test::link_chain(g, "hexnav_common", {"yaml-cpp"}).empty());
  CHECK(hexnav::test::link_chain(g, "hexnav", {"hexnav_scenario_file"}) == "hexnav -> hexnav_scenario_file");
  CHECK_FALSE(hexnav::test::link_chain(g, "hexnav-sim", {"hexnav_scenario_file"}).empty());
  const std::vector<std::string> parser{"hexnav_scenario_file", "yaml-cpp"};
  for (const char* receiver : {"hexnav_dds", "hexnav_mission_planner_core", "hexnav_mission_planner_dds", "hexnav-mission-planner",
                               "hexnav_executive_core", "hexnav_executive_dds", "hexnav-executive"}) {
    INFO(receiver);
    REQUIRE(g.count(receiver) == 1);
    CHECK(hexnav::test::link_chain(g, receiver, parser) == "");
  }
}

TEST_CASE("the parser link check finds a chain to a forbidden library", "[architecture]") {
  std::istringstream text(
      "service\tcomponents/a\tadapter;fmt::fmt\n"
      "adapter\tcomponents/a/dds\tcommon;$<LINK_ONLY:helper>\n"
      "helper\tcommon\t$<LINK_ONLY:yaml-cpp::yaml-cpp>\n"
      "common\tcommon\t\n");
  const hexnav::test::LinkGraph g = hexnav::test::parse_link_graph(text);
  CHECK(hexnav::test::link_chain(g, "service", {"yaml-cpp"}) == "service -> adapter -> helper -> yaml-cpp::yaml-cpp");
  CHECK(hexnav::test::link_chain(g, "adapter", {"helper"}) == "adapter -> helper");
  CHECK(hexnav::test::link_chain(g, "common", {"yaml-cpp"}).empty());
  CHECK(hexnav::test::link_chain(g, "nowhere", {"yaml-cpp"}).empty());
}
