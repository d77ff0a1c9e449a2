#include "hexnav/mission_planner/adapter/conversions.hpp"

#include <cassert>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "hexnav/common/path.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/dds/mission.hpp"

namespace hexnav::planner::adapter {

namespace {

// Enums arrive as whatever 32 bits the sender wrote; look at them as integers so an
// out-of-range value is a rejected sample, not undefined behaviour.
template <class E>
std::int32_t wire_value(const E& e) {
  static_assert(sizeof(E) == sizeof(std::int32_t));
  std::int32_t v = 0;
  std::memcpy(&v, &e, sizeof v);
  return v;
}

std::string num(double x) { return fmt::format("{:g}", x); }

template <class Seq>
void set_length(Seq& seq, std::size_t n) {
  hexnav::dds::reserve(seq, static_cast<std::uint32_t>(n));
  seq._length = static_cast<std::uint32_t>(n);
}

}  // namespace

std::optional<Algorithm> algorithm_from_msg(const hexnav_msg_PlanAlgorithm& a) {
  switch (wire_value(a)) {
    case hexnav_msg_ALGO_ICACO: return Algorithm::icaco;
    case hexnav_msg_ALGO_CACO: return Algorithm::caco;
    case hexnav_msg_ALGO_EXACT: return Algorithm::exact;
    default: return std::nullopt;
  }
}

std::optional<ReplanReason> reason_from_msg(const hexnav_msg_ReplanReason& r) {
  switch (wire_value(r)) {
    case hexnav_msg_REPLAN_KEY_NODE_COVERED: return ReplanReason::key_node_covered;
    case hexnav_msg_REPLAN_SUBPATH_BLOCKED: return ReplanReason::subpath_blocked;
    case hexnav_msg_REPLAN_NEW_GOAL: return ReplanReason::new_goal;
    default: return std::nullopt;
  }
}

Result<Mission> mission_from_request(const hexnav_msg_MissionRequest& r, double default_replan_deadline_ms) {
  const std::string who = hexnav::dds::describe(r);
  // The algorithm first: a request the planner cannot plan is rejected whatever its map says.
  const auto algorithm = algorithm_from_msg(r.algorithm);
  if (r.mission_id != 0 && !algorithm)
    return Error{who + ".algorithm", "unknown algorithm " + std::to_string(wire_value(r.algorithm)) + " (ALGO_ICACO, ALGO_CACO, ALGO_EXACT)"};
  // Written so that NaN fails too; any negative value means "none".
  if (r.mission_id != 0 && !(std::isfinite(r.replan_deadline_ms) && r.replan_deadline_ms <= kMaxReplanDeadlineMs))
    return Error{who + ".replan_deadline_ms", "must be finite and <= 3.6e6 ms (0: the planner's default, < 0: none), got " +
                                                  num(r.replan_deadline_ms)};
  auto scenario = hexnav::dds::scenario_from_request(r);
  if (!scenario) return scenario.error();
  Mission m;
  m.vehicle_id = r.vehicle_id;
  m.mission_id = r.mission_id;
  m.seed = r.seed;
  m.algorithm = *algorithm;
  m.replan_deadline_ms = r.replan_deadline_ms > 0.0   ? r.replan_deadline_ms
                         : r.replan_deadline_ms < 0.0 ? 0.0
                                                      : default_replan_deadline_ms;
  m.scenario = std::move(*scenario);
  // A fleet: scenario_from_request gave this vehicle's part (and checked it is one of the
  // members); the plan is the fleet's, so every member is needed too.
  const std::vector<FleetVehicle> fleet = hexnav::dds::fleet_of(r);
  if (!fleet.empty()) {
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      const FleetVehicle& v = fleet[i];
      m.fleet.push_back({v.start, v.goal, v.launch_s});
      if (static_cast<std::uint32_t>(v.id) == r.vehicle_id) m.fleet_index = i;
    }
    m.fleet_options.separation_m = m.scenario.separation_m;
    m.fleet_options.speed_mps = VehicleLimits{}.v_max_mps;
    for (const UavOverride& o : m.scenario.uav) {
      if (o.key == "v_max_mps") m.fleet_options.speed_mps = o.value;  // the last one counts, as in the executive
    }
  }
  return m;
}

std::string describe(const hexnav_msg_ReplanRequest& r) {
  return "replan_request(vehicle " + std::to_string(r.vehicle_id) + ", mission " + std::to_string(r.mission_id) +
         ", request " + std::to_string(r.request_id) + ")";
}

Result<Replan> replan_from_request(const hexnav_msg_ReplanRequest& r) {
  const std::string who = describe(r);
  const auto bad = [&](const std::string& field, const std::string& what) { return Error{who + "." + field, what}; };
  if (r.request_id == 0 || r.request_id > kMaxRequestId)
    return bad("request_id", "must be in 1.." + std::to_string(kMaxRequestId) + ", got " + std::to_string(r.request_id));
  const auto reason = reason_from_msg(r.reason);
  if (!reason)
    return bad("reason", "unknown reason " + std::to_string(wire_value(r.reason)) + " (REPLAN_KEY_NODE_COVERED, REPLAN_SUBPATH_BLOCKED, REPLAN_NEW_GOAL)");
  if (!std::isfinite(r.from_m.x_m) || !std::isfinite(r.from_m.y_m))
    return bad("from_m", "must be finite, got [" + num(r.from_m.x_m) + ", " + num(r.from_m.y_m) + "]");
  Replan out;
  out.vehicle_id = r.vehicle_id;
  out.mission_id = r.mission_id;
  out.request_id = r.request_id;
  out.reason = *reason;
  out.from_m = {r.from_m.x_m, r.from_m.y_m};
  out.avoid.reserve(r.avoid._length);
  for (std::uint32_t i = 0; i < r.avoid._length; ++i) {
    const hexnav_msg_Disk& d = r.avoid._buffer[i];
    const std::string field = "avoid[" + std::to_string(i) + "]";
    if (!std::isfinite(d.center_m.x_m) || !std::isfinite(d.center_m.y_m))
      return bad(field + ".center_m", "must be finite, got [" + num(d.center_m.x_m) + ", " + num(d.center_m.y_m) + "]");
    // Written so that NaN fails too.
    if (!(d.radius_m > 0.0 && d.radius_m <= kMaxDiskRadius_m)) return bad(field + ".radius_m", "must be in (0, 1e6], got " + num(d.radius_m));
    out.avoid.push_back({{d.center_m.x_m, d.center_m.y_m}, d.radius_m});
  }
  if (!(std::isfinite(r.inflation_m) && r.inflation_m >= 0.0)) return bad("inflation_m", "must be finite and >= 0, got " + num(r.inflation_m));
  out.inflation_m = r.inflation_m;
  if (r.has_goal) {
    if (!std::isfinite(r.goal_m.x_m) || !std::isfinite(r.goal_m.y_m))
      return bad("goal_m", "must be finite, got [" + num(r.goal_m.x_m) + ", " + num(r.goal_m.y_m) + "]");
    out.goal_m = Vec2{r.goal_m.x_m, r.goal_m.y_m};
  }
  return out;
}

std::optional<Error> check_mission(const hexnav_msg_ReplanRequest& r, std::uint64_t current_mission_id) {
  if (r.mission_id == current_mission_id && current_mission_id != 0) return std::nullopt;
  return Error{describe(r) + ".mission_id",
               current_mission_id == 0 ? "vehicle " + std::to_string(r.vehicle_id) + " has no mission"
                                       : std::to_string(r.mission_id) + " is not the vehicle's current mission " +
                                             std::to_string(current_mission_id)};
}

hexnav_msg_PlanStatus to_msg(AnswerStatus s) {
  switch (s) {
    case AnswerStatus::ok: return hexnav_msg_PLAN_OK;
    case AnswerStatus::no_path: return hexnav_msg_PLAN_NO_PATH;
    case AnswerStatus::rejected: return hexnav_msg_PLAN_REJECTED;
  }
  return hexnav_msg_PLAN_REJECTED;
}

void to_global_path(const Answer& a, const Mission* mission, std::int64_t stamp_ns, hexnav_msg_GlobalPath& out) {
  out.vehicle_id = a.vehicle_id;
  out.stamp_ns = stamp_ns;
  out.mission_id = a.mission_id;
  out.plan_id = a.plan_id;
  out.status = to_msg(a.status);
  hexnav::dds::set_bounded(out.reason, a.status == AnswerStatus::ok ? std::string_view{} : std::string_view{a.reason});
  hexnav::dds::set_bounded(out.algorithm, a.algorithm ? to_string(*a.algorithm) : std::string_view{});
  out.seed = a.seed;
  out.runtime_ms = a.runtime_ms;
  out.cost = out.length_km = out.threat_cost = 0.0;
  out.turns = 0;
  // The certificate: a finite gap against a known optimum, else -1 (a CACO path has none).
  const bool certified = a.status == AnswerStatus::ok && a.gap_pct && a.optimum_cost && std::isfinite(*a.gap_pct) &&
                         std::isfinite(*a.optimum_cost);
  out.optimum_cost = certified ? *a.optimum_cost : -1.0;
  out.gap_pct = certified ? *a.gap_pct : -1.0;
  out.deadline_hit = a.status == AnswerStatus::ok && a.deadline_hit;
  out.cells._length = out.key_node_cells._length = out.key_nodes_m._length = 0;
  const std::optional<GeoOrigin> origin = mission ? mission->scenario.origin : std::nullopt;
  out.has_origin = origin.has_value();
  out.origin = origin ? hexnav_msg_GeoPoint{origin->point.lat_deg, origin->point.lon_deg, origin->point.alt_m} : hexnav_msg_GeoPoint{};
  out.origin_at_m = origin ? hexnav_msg_Point2{origin->at_m.x, origin->at_m.y} : hexnav_msg_Point2{};
  const bool ok = a.status == AnswerStatus::ok && !a.cells.empty();
  hexnav::dds::set_bounded(out.flown, ok ? std::string_view{a.flown} : std::string_view{});
  hexnav::dds::set_bounded(out.flown_why, ok ? std::string_view{a.flown_why} : std::string_view{});
  out.optimum_turns = ok && a.optimum_turns ? *a.optimum_turns : -1;
  if (!ok) return;

  assert(mission != nullptr && mission->mission_id == a.mission_id);
  const Map& map = mission->scenario.map;
  const Grid& grid = map.grid();
  const PathMetrics pm = path_metrics(map, mission->scenario.cost_model(), a.cells);
  out.cost = pm.cost.cost;
  out.length_km = pm.cost.length_km;
  out.threat_cost = pm.cost.threat;
  out.turns = pm.turns;
  set_length(out.cells, a.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) out.cells._buffer[i] = {a.cells[i].row, a.cells[i].col};
  std::vector<Cell> keys = a.key_nodes.empty() ? key_nodes(grid, a.cells) : a.key_nodes;
  std::vector<Vec2> points = path_points(grid, keys);
  if (a.via_m && keys.size() > 1) {  // a pocket exit's point off the graph: its cell is the one under it
    const std::optional<Cell> under = grid.cell_at(*a.via_m);
    keys.insert(keys.begin() + 1, under ? *under : keys.front());
    points.insert(points.begin() + 1, *a.via_m);
  }
  set_length(out.key_node_cells, keys.size());
  set_length(out.key_nodes_m, points.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    out.key_node_cells._buffer[i] = {keys[i].row, keys[i].col};
    out.key_nodes_m._buffer[i] = {points[i].x, points[i].y};
  }
}

}  // namespace hexnav::planner::adapter
