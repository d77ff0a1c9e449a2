#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hexnav/common/cost.hpp"
#include "hexnav/common/map.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/mission_planner/replan.hpp"

namespace hexnav::flight {

// Planners as the closed loop calls them (the mission planner's functions, so `hexnav fly` and
// the DDS mission planner give the same answers).
using planner::Plan;
using planner::Planner;
using planner::cells_covered;
using planner::exact_planner;
using planner::icaco_planner;
using planner::ReplanAnswer;

struct FlightOptions {
  executive::ExecutiveConfig exec;  // usually ExecutiveConfig::from_overrides(scenario.uav)
  std::uint64_t seed = 1;           // the global plan's seed; replan k uses seed + k
  // 0: automatic, 4x the planned path at v_max plus the replanning budget plus 2 minutes.
  double max_time_s = 0.0;
  // 0 (the default): every pop-up appears at its scenario's appear_s; one born on top of the
  // vehicle, or too close to stop, is an incursion (docs/flight.md#pop-ups). > 0: the old guard,
  // a pop-up does not appear while the vehicle is closer than this to its disk (deferred until
  // it is not).
  double popup_guard_m = 0.0;
  // A flight whose executive holds with no way on (no path, replan limit) ends after this long.
  double hold_settle_s = 10.0;
  // Cells within a pop-up's radius plus this are obstacles for a replan (default: the safety radius).
  double popup_inflation_m = -1.0;
  // Fault injection: the first this many replan requests go unanswered (a lost request); the
  // executive asks again after replan_timeout_s and holds `replan_unanswered` after
  // replan_retries (docs/executive.md#replanning).
  int drop_replan_requests = 0;
  // Fleets (fly_fleet): a ground station's HOLD to vehicle `vehicle_id` at mission time from_s and
  // its RESUME at to_s, each at the first tick at or after it (a vehicle stopped among the others).
  struct Hold {
    int vehicle_id = 0;
    double from_s = 0.0;
    double to_s = 0.0;
  };
  std::vector<Hold> holds;
};

// One control period, recorded after the vehicle moved.
struct Sample {
  double t_s = 0.0;
  VehicleState state;
  int subpath = 0;
  executive::Mode mode = executive::Mode::idle;
  executive::Reason reason = executive::Reason::none;
  double clearance_m = 0.0;  // truth: the swept segment of this period to the nearest thing
  bool violation = false;
  bool fallback = false;
  double cycle_us = 0.0;     // wall time of the executive's step
};

struct PopupEvent {
  std::string name;
  double scheduled_s = 0.0;
  double appeared_s = -1.0;  // -1: never appeared (the flight ended first)
  bool deferred = false;     // it appeared later than scheduled (popup_guard_m)
  Vec2 vehicle_m;            // where the vehicle was when it appeared
  // It appeared with the vehicle inside it or closer to its edge than the vehicle could stop
  // in: until the vehicle is out and could stop short of it, it is no violation (docs/flight.md#pop-ups).
  bool incursion = false;
  double inside_s = 0.0;     // time the vehicle spent inside it during the incursion
  double max_depth_m = 0.0;  // deepest the vehicle was inside it during the incursion
};

struct ReplanEvent {
  double t_s = 0.0;
  executive::Reason reason = executive::Reason::none;
  std::optional<Cell> from;  // the cell the vehicle was over; none when it was not over a free cell
  bool ok = false;
  std::string message;
  std::vector<Cell> cells;
  std::vector<Vec2> key_nodes_m;  // what the executive was given to fly (ok only)
  bool pocket_exit = false;       // planner::ReplanAnswer::pocket_exit
  double planner_ms = 0.0;
  // The answer's certificate (ok only): its certified gap to the exact optimum, % (none for
  // CACO), and whether the replan's deadline ended the run (docs/mission-planner.md#anytime-replans).
  std::optional<double> gap_pct;
  bool deadline_hit = false;
  std::string flown;  // whose path flies ("icaco", "exact", ...; Plan::flown), ok only
};

// Wall time of the executive's step() per control period.
struct CycleStats {
  long cycles = 0;
  long overruns = 0;  // steps that took longer than the control period
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double mean_us = 0.0;
};
// Statistics of cycle times (us); overruns are those above period_s. Percentiles are the sorted
// sample at q * (n - 1).
CycleStats cycle_stats(std::vector<double> cycle_us, double period_s);

struct FlightResult {
  bool reached = false;
  executive::Mode end_mode = executive::Mode::idle;
  std::string end_reason;  // why the flight ended ("arrived", "holding: no_path", "time limit", ...)
  CostBreakdown cost;      // F of the flown trajectory (docs/model.md)
  double total_time_s = 0.0;
  std::vector<double> subpath_times_s;  // key node i to i+1, in order (across replans)
  double min_clearance_m = 0.0;         // to obstacles, the boundary and appeared pop-ups
  double min_terrain_clearance_m = 0.0;
  double min_popup_clearance_m = 0.0;   // +inf when no pop-up appeared
  int violations = 0;                   // periods whose swept segment touched something (not an incursion's pop-up)
  int incursions = 0;                   // pop-ups that appeared as incursions (PopupEvent::incursion)
  double incursion_time_s = 0.0;        // summed time inside them
  double incursion_max_depth_m = 0.0;
  int replans = 0;
  std::vector<Cell> global_path;
  std::vector<Cell> key_nodes;
  PathMetrics plan_metrics;
  double plan_ms = 0.0;
  std::optional<double> plan_gap_pct;  // the initial plan's certified gap to the exact optimum, % (none: CACO)
  std::string plan_flown;              // whose path flies ("icaco", "exact", "caco") and why (Plan::flown, flown_why)
  std::string plan_flown_why;
  std::optional<int> plan_optimum_turns;  // the fewest turns of an optimal path (none: CACO)
  std::vector<Sample> samples;  // samples[0] is the take-off state at t = 0
  std::vector<PopupEvent> popups;
  std::vector<ReplanEvent> replan_events;
  CycleStats cycle;
  executive::IdwaCounters idwa;
  executive::ExecutiveCounters exec;
  VehicleLimits limits;     // the limits flown (from the options)
  long vehicle_clamps = 0;  // commands the vehicle model had to limit (0 when IDWA keeps its window)
  double wall_ms = 0.0;
};

// Plans the scenario and flies the plan in closed loop: vehicle model, pop-ups at their times,
// the executive at the control period, in simulated time as fast as the CPU allows.
// An Error when the options do not validate or the initial plan finds no path.
Result<FlightResult> fly(const Scenario& scenario, const FlightOptions& options, const Planner& planner);

// The mission planner's answer to a replan request (planner::replan_around) with the
// executive's known pop-ups as the keep-out disks, on `graph`: the mission's map under its
// threats, kept for all its replans as the planner service keeps it (pop-ups never enter it:
// replan_around closes them on a narrower copy). The answer is the one a graph built for the
// replan gives, bit for bit.
ReplanAnswer replan_around(const planner::CellGraph& graph, Vec2 from_m, Cell goal,
                           std::span<const executive::KnownPopup> popups, double inflation_m, const Planner& planner,
                           std::uint64_t seed, double acceptance_radius_m = 200.0);
// The same, a graph built from `map` and `model` for this one replan.
ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal,
                           std::span<const executive::KnownPopup> popups, double inflation_m, const Planner& planner,
                           std::uint64_t seed, double acceptance_radius_m = 200.0);

// The mission planner's part of an offline flight, instantly in simulated time: replan_around
// from where `exec` asks, its known pop-ups closed; the executive gets the new path (the answer's
// key nodes, the first move's cell among them) or is told there is none. The event is for the
// recorder, stamped t_s. One rule for `hexnav fly` and its fleet loop, which plan every replan
// of a flight on its one kept `graph` (built at the first).
ReplanEvent answer_replan(executive::Executive& exec, const planner::CellGraph& graph, Cell goal, double inflation_m,
                          const Planner& planner, std::uint64_t seed, double t_s);
// The same, a graph built from `map` and `model` for this one replan.
ReplanEvent answer_replan(executive::Executive& exec, const Map& map, const CostModel& model, Cell goal,
                          double inflation_m, const Planner& planner, std::uint64_t seed, double t_s);

// The stable files of docs/cli.md: trajectory.csv and summary.json. extra_json, when given, is a
// JSON object whose members are appended to the summary's (the simulator's "dds" section).
// With an origin (docs/scenarios.md#geodetic-origin) two columns follow: lat_deg, lon_deg of x_m, y_m.
std::string trajectory_csv(const FlightResult& r, const std::optional<GeoOrigin>& origin = std::nullopt);
std::string summary_json(const Scenario& scenario, const FlightResult& r, std::uint64_t seed,
                         std::string_view extra_json = {});

}  // namespace hexnav::flight
