#pragma once

#include <string>

#include "hexnav/common/uncertain.hpp"
#include "hexnav/common/vec2.hpp"

namespace hexnav {

// A static threat zone known before take-off (radar, EM interference): a disk, passable at an
// uncertain cost per km flown inside it.
struct ThreatZone {
  std::string name;
  Vec2 center_m;
  double radius_m = 0.0;
  UncertainDistribution cost_per_km = UncertainDistribution::constant(0.0);
};

// A pop-up ("random") threat: a disk unknown to the mission planner that appears at appear_s
// seconds after take-off. Entering it once it has appeared is a violation.
struct Popup {
  std::string name;
  Vec2 center_m;
  double radius_m = 0.0;
  double appear_s = 0.0;
};

}  // namespace hexnav
