#pragma once

#include <cstdint>
#include <string>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"

namespace hexnav::scengen {

// What generate() makes (docs/scenarios.md, "Generator"). Sizes of blobs and threat zones are
// in cells (multiples of spacing_m), so one parameter set fits any spacing. The same
// parameters give the same scenario, byte for byte through to_yaml, on every platform.
struct GeneratorParams {
  std::string name;  // scenario name; empty: "random-<rows>x<cols>-s<seed>"
  std::uint64_t seed = 1;

  // Grid.
  Layout layout = Layout::hex;
  int rows = 50;             // 2..4096
  int cols = 50;             // 2..4096
  double spacing_m = 1000.0;  // > 0, centre-to-centre distance of adjacent cells

  // Terrain: obstacle blobs ("massifs") are added until at least this fraction of the cells
  // is blocked (then the carve may free a few). 0 gives an empty map. In [0, 0.6].
  double obstacle_density = 0.2;
  // Radius of one blob, in cells, drawn uniformly in [min, max]; 0 < min <= max. A blob is
  // the union of 1-3 overlapping disks, so it is lumpy, not round.
  double blob_radius_min_cells = 1.5;
  double blob_radius_max_cells = 4.0;

  // Start and goal: drawn among the cells of the bottom-left and top-right corner squares
  // whose side is this fraction of the grid (at least one cell). In (0, 0.5].
  double corner_fraction = 0.1;
  // No obstacle within this many cells of the start and the goal, so neither is walled in.
  double clear_radius_cells = 1.5;

  // Static threat zones (known to the planner), each with an uncertain cost per km whose
  // distribution kind cycles linear, zigzag, normal, lognormal, constant from a random first
  // kind. Centres avoid the start and goal (neither lies inside a zone) when they can.
  int threat_count = 3;                 // >= 0
  double threat_radius_min_cells = 1.5;  // 0 < min <= max
  double threat_radius_max_cells = 4.0;
  double threat_cost_min = 0.5;  // expected cost per km, drawn in [min, max]; 0 <= min <= max
  double threat_cost_max = 3.0;

  // Pop-up threats (unknown to the planner), appearing at a time in [min, max] seconds.
  int popup_count = 0;  // >= 0
  double popup_radius_min_cells = 0.5;  // 0 < min <= max
  double popup_radius_max_cells = 1.5;
  double popup_appear_min_s = 10.0;  // 0 <= min <= max
  double popup_appear_max_s = 120.0;

  // Cost weights F = k1 * f + k2 * C, written into the scenario.
  double k1 = 1.0;
  double k2 = 1.0;
};

// Checks the parameters; the Error names the first bad field (where = the field's name).
Result<bool> validate(const GeneratorParams& params);

// A valid scenario (parse_scenario(to_yaml(s)) accepts it): start near the bottom-left, goal
// near the top-right, the goal always reachable (a corridor is carved through the blobs when
// they cut it off). Errors only for invalid parameters.
Result<Scenario> generate(const GeneratorParams& params);

}  // namespace hexnav::scengen
