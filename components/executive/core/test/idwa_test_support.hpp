// Shared by the IDWA test files (idwa_test, idwa_safety_test): an open map and a cruising state.
#pragma once

#include "hexnav/executive/idwa.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "hexnav/common/param_table.hpp"
#include "hexnav/common/rng.hpp"
#include "hexnav/common/vehicle.hpp"
#include "test_maps.hpp"

namespace hexnav::executive::idwa_test {

using namespace hexnav;
using namespace hexnav::executive;

inline constexpr double kPi = std::numbers::pi;

// 10 x 10, one obstacle cell at (5, 6).
inline Map open_map() {
  Map m(Grid(Layout::hex, 10, 10, 1000.0));
  m.set_obstacle({5, 6});
  return m;
}

inline VehicleState cruising(Vec2 p, double heading, double v = 40.0, double w = 0.0) {
  VehicleState s;
  s.position_m = p;
  s.heading_rad = heading;
  s.v_mps = v;
  s.omega_radps = w;
  return s;
}


}  // namespace hexnav::executive::idwa_test
