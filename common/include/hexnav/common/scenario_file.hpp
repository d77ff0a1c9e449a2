#pragma once

// Scenario files (docs/scenarios.md): reading them and writing them back. The library
// hexnav_scenario_file (yaml-cpp); only the tools that read a scenario file link it (the CLI, the
// simulator and its ground station, the bridge's --scenario, scengen, geoio): the planner and
// executive services get the mission as MissionRequest fields (tests/architecture_test.cpp
// checks that they do not link it).

#include <filesystem>
#include <string>
#include <string_view>

#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"

namespace hexnav {

// Reads and validates a scenario. Every error is an Error with where = "FILE:LINE" (the line of
// the offending YAML node, 1-based) and what = what is wrong with it.
Result<Scenario> load_scenario(const std::filesystem::path& file);
// The same from text; `source_name` stands for FILE in errors.
Result<Scenario> parse_scenario(std::string_view yaml, std::string_view source_name);

// Writes a scenario back as YAML in the canonical layout (map picture, threats, pop-ups);
// parse_scenario(to_yaml(s)) gives s back.
std::string to_yaml(const Scenario& scenario);

}  // namespace hexnav
