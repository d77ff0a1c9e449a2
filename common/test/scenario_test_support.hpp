// Shared by the scenario format's test files (scenario_test, scenario_rules_test,
// scenario_fleet_test): a valid base file, the error checker, and a field-by-field comparison.
#pragma once

#include "hexnav/common/scenario_file.hpp"

#include <catch2/catch.hpp>

#include <string>

namespace hexnav::scenario_test {

// A valid scenario, 7 lines long; error cases append lines from line 8 on.
inline const std::string kBase =
    "name: t\n"              // 1
    "grid:\n"                // 2
    "  rows: 4\n"            // 3
    "  cols: 5\n"            // 4
    "  spacing_m: 1000\n"    // 5
    "start: [0, 0]\n"        // 6
    "goal: [3, 4]\n";        // 7

// The same grid with a picture (lines 6-10), start and goal on lines 11-12.
inline std::string with_picture(const std::string& picture, const std::string& start = "[0, 0]",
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
inline void check_error(const std::string& yaml, int line, const std::string& fragment) {
  const auto r = parse_scenario(yaml, "t.yaml");
  INFO("yaml:\n" << yaml);
  REQUIRE_FALSE(r.ok());
  INFO("error: " << r.error().to_string());
  CHECK(r.error().where == "t.yaml:" + std::to_string(line));
  CHECK_THAT(r.error().what, Catch::Matchers::Contains(fragment));
}

inline Scenario parse_ok(const std::string& yaml) {
  auto r = parse_scenario(yaml, "t.yaml");
  INFO("yaml:\n" << yaml);
  if (!r.ok()) FAIL(r.error().to_string());
  return std::move(r).value();
}

inline void check_same(const Scenario& a, const Scenario& b) {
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
inline const std::string kFull =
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


}  // namespace hexnav::scenario_test
