// Shared by the hexnav CLI's test files (cli_test, cli_fly_test, cli_experiment_test): running
// the hexnav binary, the library's scenarios, a small scenario to edit, JSON helpers.
#pragma once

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
inline ProcessResult run_hexnav(const std::vector<std::string>& args) {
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

inline std::filesystem::path source_dir() {
  const char* s = std::getenv("HEXNAV_SOURCE_DIR");
  return s != nullptr ? std::filesystem::path(s) : std::filesystem::current_path();
}

inline std::filesystem::path library_scenario(const std::string& name) {
  return source_dir() / "sim" / "scenarios" / (name + ".yaml");
}


}  // namespace hexnav::test

namespace hexnav::cli_test {

using hexnav::test::library_scenario;
using hexnav::test::run_hexnav;
using hexnav::test::TempDir;
using nlohmann::json;


inline std::vector<hexnav::Cell> cells_of(const json& a) {
  std::vector<hexnav::Cell> cells;
  for (const auto& c : a) cells.push_back({c.at(0).get<int>(), c.at(1).get<int>()});
  return cells;
}

inline void check_run_fields(const json& r) {
  for (const char* key : {"seed", "cost", "length_km", "threat_cost", "turns", "cells", "key_nodes", "best_iteration",
                          "convergence", "runtime_ms"}) {
    INFO(key);
    CHECK(r.contains(key));
  }
}

// A small scenario written into dir, with `edit` applied to the base text.
inline constexpr const char* kBase =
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

inline std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}


}  // namespace hexnav::cli_test
