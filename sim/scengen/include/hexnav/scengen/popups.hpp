#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/common/threat.hpp"

namespace hexnav::scengen {

// Where place_popups() puts pop-up threats (docs/scenarios.md, "Pop-up placement"). Lengths are
// fractions of the grid spacing so one parameter set fits any map. The pop-ups sit across the
// planned path and appear while the vehicle is still short of them (`hexnav experiment table4`):
// a replanner that reacts in time can always dodge, so a violation is the replanner's fault.
struct PopupPlacement {
  int count = 1;                        // 0..16
  double radius_min_frac = 0.35;        // radius range, as fractions of grid spacing
  double radius_max_frac = 0.6;
  double along_min_frac = 0.2;          // where on the path (fraction of its length)
  double along_max_frac = 0.85;
  double lateral_max_frac = 0.3;        // centre offset from the path, fraction of spacing
  double cruise_speed_mps = 50.0;       // fastest the vehicle can fly (v_max): sets appear times
  double lead_min_s = 10.0;             // a pop-up appears this long (range) before the vehicle,
  double lead_max_s = 30.0;             //   flying at cruise speed along the path, would reach its edge
  double min_separation_frac = 1.5;     // between pop-up centres, in spacings
  double endpoint_clearance_frac = 1.2; // centre at least radius + this*spacing from start and goal centres
};

// Checks the parameters; the Error names the first bad field (where = the field's name).
Result<bool> validate(const PopupPlacement& p);

// Pop-ups on the given cell path (a planned global path through cell centres), seeded. The
// vehicle is taken to be at path.front() at t = 0. The result replaces the scenario's pop-ups
// (separation is only checked among the new ones).
// Named "popup-1".."popup-N" in order of appearance. Deterministic for (scenario, path, params, seed).
// Returns an Error when the path is too short to place `count` pop-ups under these rules
// (after a bounded number of attempts), naming why.
Result<std::vector<Popup>> place_popups(const Scenario& s, std::span<const Cell> path, const PopupPlacement& p,
                                        std::uint64_t seed);

}  // namespace hexnav::scengen
