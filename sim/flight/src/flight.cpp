#include "hexnav/flight/flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include <fmt/format.h>

#include "hexnav/common/geodetic.hpp"
#include "hexnav/common/threat_field.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/rt/percentiles.hpp"

namespace hexnav::flight {

namespace {

using executive::Executive;
using executive::ExecutiveInputs;
}  // namespace

CycleStats cycle_stats(std::vector<double> us, double period_s) {
  CycleStats c;
  c.cycles = static_cast<long>(us.size());
  if (us.empty()) return c;
  std::sort(us.begin(), us.end());
  c.p50_us = rt::quantile_sorted(us, 0.5);
  c.p99_us = rt::quantile_sorted(us, 0.99);
  c.max_us = us.back();
  double sum = 0.0;
  for (double x : us) sum += x;
  c.mean_us = sum / static_cast<double>(us.size());
  c.overruns = static_cast<long>(us.end() - std::upper_bound(us.begin(), us.end(), period_s * 1e6));
  return c;
}

ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal,
                           std::span<const executive::KnownPopup> popups, double inflation_m, const Planner& planner,
                           std::uint64_t seed, double acceptance_radius_m) {
  std::vector<planner::Keepout> keepouts;
  keepouts.reserve(popups.size());
  for (const executive::KnownPopup& kp : popups) keepouts.push_back({kp.center_m, kp.radius_m});
  return planner::replan_around(map, model, from_m, goal, keepouts, inflation_m, planner, seed, acceptance_radius_m);
}

ReplanEvent answer_replan(Executive& exec, const Map& map, const CostModel& model, Cell goal, double inflation_m,
                          const Planner& planner, std::uint64_t seed, double t_s) {
  const executive::ReplanRequest& req = exec.replan_request();
  ReplanEvent ev;
  ev.t_s = t_s;
  ev.reason = req.reason;
  const ReplanAnswer a = replan_around(map, model, req.from_m, goal, exec.known_popups(), inflation_m, planner, seed,
                                       exec.config().acceptance_radius_m);
  ev.from = a.from;
  ev.planner_ms = a.plan.runtime_ms;
  if (a.plan.cells.empty()) {
    ev.message = a.plan.message;
    exec.path_unavailable();
  } else {
    ev.ok = true;
    ev.cells = a.plan.cells;
    ev.key_nodes_m = planner::replan_points(map.grid(), a);
    ev.pocket_exit = a.pocket_exit;
    ev.gap_pct = a.plan.gap_pct();
    ev.deadline_hit = a.plan.deadline_hit();
    ev.flown = a.plan.flown;
    exec.set_path(ev.key_nodes_m);
  }
  return ev;
}

Result<FlightResult> fly(const Scenario& scenario, const FlightOptions& options, const Planner& planner) {
  if (auto bad = options.exec.validate()) return Error{scenario.source, "uav." + *bad};
  const auto wall0 = std::chrono::steady_clock::now();
  const Map& map = scenario.map;
  const CostModel model = scenario.cost_model();

  const Plan plan = planner(map, model, scenario.start, scenario.goal, options.seed);
  if (plan.cells.empty()) return Error{scenario.source, "the global planner found no path: " + plan.message};

  executive::ExecutiveConfig ec = options.exec;
  // The executive must be able to hold every pop-up the scenario can show it.
  ec.popup_capacity = std::max(ec.popup_capacity, static_cast<int>(scenario.popups.size()));
  const double dt = ec.idwa.control_period_s;
  const double inflation = options.popup_inflation_m >= 0 ? options.popup_inflation_m : ec.idwa.safety_radius_m;

  FlightRecorder rec(scenario, ec, options.popup_guard_m, options.hold_settle_s);
  rec.set_plan(plan.cells, plan.runtime_ms, plan.gap_pct(), plan.flown, plan.flown_why, plan.optimum_turns);
  Executive exec(map, ec);
  exec.set_path(rec.key_node_points());
  const VehicleState init = rec.take_off_state();
  // The simulated vehicle: the executive's limits unless the scenario's true_vehicle: differs.
  const Result<VehicleLimits> truth = true_vehicle_limits(scenario, ec.limits);
  if (!truth) return truth.error();
  VehicleModel vehicle(*truth, init);
  const long steps = rec.max_ticks(options.max_time_s);
  rec.start(init, steps);

  int dropped = 0;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    // Pop-ups appear at their time (with popup_guard_m, not while the vehicle is that close).
    rec.popups_due(t, vehicle.state().position_m, [&](int i, const Popup& p) {
      exec.report_popup(static_cast<std::int32_t>(i), p.center_m, p.radius_m);
    });

    ExecutiveInputs in;
    in.now_s = t;
    in.has_state = true;
    in.state = vehicle.state();
    in.state_stamp_s = t;
    const auto c0 = std::chrono::steady_clock::now();
    const executive::ExecutiveOutput& out = exec.step(in);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count();
    rec.cycle(us);

    if (out.replan_requested && dropped < options.drop_replan_requests) {
      ++dropped;  // lost: no answer
    } else if (out.replan_requested) {
      // The mission planner's role, instantly in simulated time: a new path from the cell the
      // vehicle is in, the known pop-ups closed.
      const auto seed = options.seed + static_cast<std::uint64_t>(exec.replan_request().id);
      rec.replan(answer_replan(exec, map, model, scenario.goal, inflation, planner, seed, t));
    }

    if (rec.decided(t, out.mode, out.subpath)) break;
    const Vec2 before = vehicle.state().position_m;
    vehicle.step(out.command, dt);
    if (rec.flown(t, before, vehicle.state(), {out.subpath, out.mode, out.reason, out.idwa.fallback, us})) break;
  }
  return rec.finish({exec.last().mode, exec.replans(), exec.idwa().counters(), exec.counters(), vehicle.clamped_commands(), wall0});
}

std::string trajectory_csv(const FlightResult& r, const std::optional<GeoOrigin>& origin) {
  std::ostringstream o;
  o.precision(10);
  o << "t_s,x_m,y_m,heading_rad,v_mps,omega_radps,subpath,mode,clearance_m" << (origin ? ",lat_deg,lon_deg" : "") << '\n';
  const std::optional<GeoFrame> frame = origin ? std::optional<GeoFrame>(GeoFrame(*origin)) : std::nullopt;
  for (const Sample& s : r.samples) {
    o << s.t_s << ',' << s.state.position_m.x << ',' << s.state.position_m.y << ',' << s.state.heading_rad << ','
      << s.state.v_mps << ',' << s.state.omega_radps << ',' << s.subpath << ',' << executive::to_string(s.mode) << ','
      << s.clearance_m;
    if (frame) {
      const GeoPoint g = frame->to_geo(s.state.position_m);
      o << ',' << fmt::format("{:.9f},{:.9f}", g.lat_deg, g.lon_deg);  // 1e-9 deg: 0.1 mm
    }
    o << '\n';
  }
  return o.str();
}

std::string summary_json(const Scenario& scenario, const FlightResult& r, std::uint64_t seed, std::string_view extra_json) {
  using Json = nlohmann::ordered_json;
  const auto fin = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  const auto cells = [](const std::vector<Cell>& cs) {
    Json a = Json::array();
    for (Cell c : cs) a.push_back({c.row, c.col});
    return a;
  };
  Json j;
  j["reached"] = r.reached;
  j["cost"] = r.cost.cost;
  j["total_time_s"] = r.total_time_s;
  j["subpath_times_s"] = r.subpath_times_s;
  j["min_clearance_m"] = fin(r.min_clearance_m);
  j["violations"] = r.violations;
  j["incursions"] = {{"count", r.incursions}, {"time_inside_s", r.incursion_time_s}, {"max_depth_m", r.incursion_max_depth_m}};
  j["replans"] = r.replans;
  j["scenario"] = scenario.name;
  j["seed"] = seed;
  j["end_mode"] = executive::to_string(r.end_mode);
  j["end_reason"] = r.end_reason;
  j["length_km"] = r.cost.length_km;
  j["threat_cost"] = r.cost.threat;
  j["min_terrain_clearance_m"] = fin(r.min_terrain_clearance_m);
  j["min_popup_clearance_m"] = fin(r.min_popup_clearance_m);
  j["plan"] = {{"cost", r.plan_metrics.cost.cost}, {"length_km", r.plan_metrics.cost.length_km},
               {"turns", r.plan_metrics.turns}, {"runtime_ms", r.plan_ms},
               {"gap_pct", r.plan_gap_pct ? fin(*r.plan_gap_pct) : Json(nullptr)},
               {"optimum_turns", r.plan_optimum_turns ? Json(*r.plan_optimum_turns) : Json(nullptr)},
               {"flown", r.plan_flown}, {"flown_why", r.plan_flown_why},
               {"cells", cells(r.global_path)}, {"key_nodes", cells(r.key_nodes)}};
  Json pops = Json::array();
  for (const PopupEvent& p : r.popups) {
    pops.push_back({{"name", p.name}, {"scheduled_s", p.scheduled_s}, {"appeared_s", p.appeared_s >= 0 ? Json(p.appeared_s) : Json(nullptr)},
                    {"deferred", p.deferred}, {"incursion", p.incursion}, {"inside_s", p.inside_s},
                    {"max_depth_m", p.max_depth_m}});
  }
  j["popups"] = pops;
  Json reps = Json::array();
  for (const ReplanEvent& e : r.replan_events) {
    reps.push_back({{"t_s", e.t_s}, {"reason", executive::to_string(e.reason)}, {"from", e.from ? Json{e.from->row, e.from->col} : Json(nullptr)},
                    {"ok", e.ok}, {"message", e.message}, {"cells", cells(e.cells)},
                    {"gap_pct", e.gap_pct ? fin(*e.gap_pct) : Json(nullptr)}, {"deadline_hit", e.deadline_hit},
                    {"flown", e.flown}});
  }
  j["replan_events"] = reps;
  j["cycle_time_us"] = {{"cycles", r.cycle.cycles}, {"overruns", r.cycle.overruns}, {"p50", r.cycle.p50_us}, {"p99", r.cycle.p99_us}, {"max", r.cycle.max_us}, {"mean", r.cycle.mean_us}};
  j["idwa"] = {{"cycles", r.idwa.cycles}, {"fallbacks", r.idwa.fallbacks}, {"candidates", r.idwa.candidates},
               {"rejected_safety", r.idwa.rejected_safety}, {"rejected_braking", r.idwa.rejected_braking},
               {"queries", r.idwa.queries}, {"escapes", r.idwa.escapes}};
  j["vehicle_clamps"] = r.vehicle_clamps;
  // The simulated vehicle differs from the believed one: what differs, and the commands it could
  // not fly as given (vehicle_clamps: limited to what the true vehicle can do).
  if (!scenario.true_vehicle.empty()) {
    Json tv = Json::object();
    for (const UavOverride& o : scenario.true_vehicle) tv[o.key] = o.value;
    j["true_vehicle"] = tv;
  }
  j["wall_ms"] = r.wall_ms;
  if (scenario.origin) {
    // Latitude/longitude beside x/y (docs/cli.md#geodetic-outputs).
    const GeoFrame frame(*scenario.origin);
    const auto place = [&](Vec2 p) {
      const GeoPoint g = frame.to_geo(p);
      return Json{{"x_m", p.x}, {"y_m", p.y}, {"lat_deg", g.lat_deg}, {"lon_deg", g.lon_deg}};
    };
    const Grid& grid = scenario.map.grid();
    Json keys = Json::array();
    for (Cell c : r.key_nodes) keys.push_back(place(grid.center(c)));
    const GeoOrigin& o = *scenario.origin;
    j["geo"] = {{"origin", {{"lat_deg", o.point.lat_deg}, {"lon_deg", o.point.lon_deg}, {"alt_m", o.point.alt_m},
                            {"at_m", {o.at_m.x, o.at_m.y}}, {"flight_alt_m", o.flight_alt_m}}},
                {"start", place(grid.center(scenario.start))},
                {"goal", place(grid.center(scenario.goal))},
                {"key_nodes", keys},
                {"end", r.samples.empty() ? Json(nullptr) : place(r.samples.back().state.position_m)}};
  }
  if (!extra_json.empty()) {
    const Json extra = Json::parse(extra_json);
    for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = *it;
  }
  return j.dump(2) + "\n";
}

}  // namespace hexnav::flight
