#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/threat.hpp"

namespace hexnav {

// One `uav:` override (name -> value), kept with its line for the component that owns the
// parameter to validate (the executive, see docs/scenarios.md).
struct UavOverride {
  std::string key;
  double value = 0.0;
  int line = 0;
};

// A scenario file (docs/scenarios.md), validated.
struct Scenario {
  std::string name;
  Map map{Grid(Layout::hex, 2, 2, 1000.0)};
  Cell start;
  Cell goal;
  CostWeights weights;
  std::vector<ThreatZone> threats;
  std::vector<Popup> popups;
  std::vector<UavOverride> uav;
  std::string source;  // the file it was read from, or "<string>"

  CostModel cost_model() const { return CostModel(threats, weights); }
};

// Reads and validates a scenario. Every error is an Error with where = "FILE:LINE" (the line of
// the offending YAML node, 1-based) and what = what is wrong with it.
Result<Scenario> load_scenario(const std::filesystem::path& file);
// The same from text; `source_name` stands for FILE in errors.
Result<Scenario> parse_scenario(std::string_view yaml, std::string_view source_name);

// Writes a scenario back as YAML in the canonical layout (map picture, threats, pop-ups);
// parse_scenario(to_yaml(s)) gives s back.
std::string to_yaml(const Scenario& scenario);

}  // namespace hexnav
