#pragma once

// What the planner service holds per vehicle, in plain C++ (no IDL types): the mission it plans
// on and a replan request it answers. conversions.hpp makes them from samples.

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vec2.hpp"
#include "hexnav/mission_planner/fleet.hpp"
#include "hexnav/mission_planner/replan.hpp"

namespace hexnav::planner::adapter {

enum class Algorithm : std::uint8_t { icaco, caco, exact };
// "icaco", "caco", "exact": GlobalPath.algorithm and the log.
std::string_view to_string(Algorithm a);
// The core planner of an algorithm (planner.hpp); bounds.cancel stops it early.
// deadline_ms > 0: ICACO runs anytime (icaco_planner's deadline_ms); the others ignore it.
// max_gap_pct: ICACO's plan flies when its certified gap is at most this, else the exact
// fewest-turn path (icaco_planner); the others ignore it.
Planner planner_for(Algorithm a, double deadline_ms = 0.0, double max_gap_pct = kDefaultMaxGapPct);

// A vehicle's current mission: the request's numbering and its validated scenario. Pop-ups in
// the scenario are the simulator's and are never used here.
struct Mission {
  std::uint32_t vehicle_id = 0;
  std::uint64_t mission_id = 0;  // > 0
  std::uint64_t seed = 0;        // of plan 1; the answer to replan request k uses seed + k
  Algorithm algorithm = Algorithm::icaco;
  Scenario scenario;  // this vehicle's (a fleet's: vehicle_scenario, its start and goal)
  // Wall-clock budget of each replan's ICACO run (anytime: the best path by then and its gap to
  // the optimum); 0: none. From the request's replan_deadline_ms, or when that is 0 the service's
  // --replan-deadline-ms (mission_from_request). The initial plan has none.
  double replan_deadline_ms = kDefaultReplanDeadlineMs;
  // ICACO's plan flies when its certified gap is at most this (%), else the exact fewest-turn
  // path: the service's max_gap_pct (--max-gap-pct).
  double max_gap_pct = kDefaultMaxGapPct;
  // A fleet mission (the request's scenario has `vehicles:`): every member in the scenario's
  // order, this vehicle's index among them and the options `hexnav fly` plans the fleet with
  // (speed v_max_mps of the uav: overrides, the fleet's separation). Plan 1 is member
  // fleet_index's plan of plan_fleet, as hexnav fly's; empty for one vehicle.
  std::vector<FleetMember> fleet;
  std::size_t fleet_index = 0;
  FleetPlanOptions fleet_options;

  bool is_fleet() const { return !fleet.empty(); }
  // The seed of this vehicle's plans: a fleet member's is member_seed(seed, index), as hexnav
  // fly's; the answer to replan request k uses plan_seed() + k.
  std::uint64_t plan_seed() const { return is_fleet() ? member_seed(seed, fleet_index) : seed; }
};

// The cell graph of the mission's map under its threats (planner.hpp): what its answers plan on.
// The planner service builds it with the mission's first answer and keeps it for every replan
// of the mission; a new mission request is a new Mission and gets its own (pop-ups never enter
// it: each replan closes them on a narrower copy that reuses its move costs).
std::shared_ptr<const CellGraph> mission_graph(const Mission& mission);

enum class ReplanReason : std::uint8_t { key_node_covered, subpath_blocked, new_goal };
std::string_view to_string(ReplanReason r);

// A replan request whose fields are valid (finite, in range); whether it belongs to the
// vehicle's current mission is checked separately (check_mission in conversions.hpp), because a
// restarted planner may get the request before its mission.
struct Replan {
  std::uint32_t vehicle_id = 0;
  std::uint64_t mission_id = 0;
  std::uint32_t request_id = 0;  // 1 .. 2^32 - 2, so that plan_id = 1 + request_id fits
  ReplanReason reason = ReplanReason::key_node_covered;
  Vec2 from_m;                   // where the vehicle was, map frame
  std::vector<Keepout> avoid;    // the pop-ups the executive knows
  double inflation_m = 0.0;      // added to every disk's radius
  std::optional<Vec2> goal_m;    // a new goal (a ground station's NEW_GOAL); else the mission's

  std::uint32_t plan_id() const { return request_id + 1; }
  std::uint64_t seed(const Mission& m) const { return m.plan_seed() + request_id; }
};

}  // namespace hexnav::planner::adapter
