#pragma once

// Planning a fleet: every vehicle's global path with the earlier vehicles' planned paths known
// (docs/model.md#fleets, docs/mission-planner.md#fleets).

#include <cstdint>
#include <span>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/mission_planner/planner.hpp"

namespace hexnav::planner {

// One vehicle to plan for.
struct FleetMember {
  Cell start;
  Cell goal;
  double launch_s = 0.0;
};

struct FleetPlanOptions {
  double speed_mps = 50.0;      // the speed the timing assumes (the vehicles' v_max)
  double separation_m = kDefaultSeparationM;  // the fleet's separation (scenario.hpp's fleet.separation_m default)
  // F added for each cell shared with an earlier vehicle at a similar time (a constant-cost
  // zone over the cell: k1 * cost_per_km * the length flown in it, about one spacing).
  double share_cost = 4.0;
  int rounds = 3;               // plans per vehicle at most (the first without penalties)
};

// A cell of a path with the time the vehicle is expected over its centre.
struct TimedCell {
  Cell cell;
  double t_s = 0.0;
};

// Two vehicles are over one cell at similar times when their times there differ by less than
// (spacing + 2 * separation) / speed: the time one needs to cross the cell and keep the
// separation on both sides.
double share_window_s(const Grid& grid, const FleetPlanOptions& options);
// The times along a cell path: launch_s plus the distance flown between centres over speed.
std::vector<TimedCell> timed_cells(const Grid& grid, std::span<const Cell> cells, double launch_s, double speed_mps);
// The cells of `path` (indices) shared with any of `earlier` at similar times.
std::vector<int> shared_cells(std::span<const TimedCell> path, std::span<const std::vector<TimedCell>> earlier,
                              double window_s);

struct FleetPlan {
  std::vector<Plan> plans;         // one per member, in order; empty cells when none was found
  std::vector<int> shared;         // per member: cells of its chosen plan still shared with earlier ones
  std::vector<int> rounds;         // per member: plans made
};

// Plans the members in order (the first has priority, it is planned alone). Member i's first
// plan is made with the scenario's cost model and seed + i * 7919; when it shares cells with
// earlier members' plans at similar times, each shared cell becomes a zone of constant cost
// share_cost (k1 > 0) and it is planned again, up to `rounds` plans; the plan kept is the one
// with the fewest shared cells, then the least true cost (F without the penalties).
FleetPlan plan_fleet(const Map& map, const CostModel& model, std::span<const FleetMember> members,
                     const FleetPlanOptions& options, const Planner& planner, std::uint64_t seed,
                     const Bounds& bounds = {});

// The seed member i's plans and replans start from (member 0: `seed`, as a lone vehicle).
inline std::uint64_t member_seed(std::uint64_t seed, std::size_t i) { return seed + 7919u * i; }

}  // namespace hexnav::planner
