#pragma once
// The scenario library for tests: one loader instead of a copy in every test file.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "hexnav/common/scenario_file.hpp"

namespace hexnav::test {

// sim/scenarios/NAME.yaml of the source tree (HEXNAV_SOURCE_DIR, set by CTest), loaded and valid.
inline Scenario load(const std::string& name) {
  const char* d = std::getenv("HEXNAV_SOURCE_DIR");
  Result<Scenario> s = load_scenario(std::string(d != nullptr ? d : ".") + "/sim/scenarios/" + name + ".yaml");
  REQUIRE(s.ok());
  return *s;
}

}  // namespace hexnav::test
