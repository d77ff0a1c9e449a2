#include "hexnav/flight/flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hexnav/common/threat_field.hpp"

namespace hexnav::flight {

namespace {

using executive::Executive;
using executive::ExecutiveInputs;
using executive::Mode;
using executive::Reason;

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

CycleStats cycle_stats(std::vector<double> us, double period_s) {
  CycleStats c;
  c.cycles = static_cast<long>(us.size());
  if (us.empty()) return c;
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return us[static_cast<std::size_t>(q * static_cast<double>(us.size() - 1))]; };
  c.p50_us = at(0.5);
  c.p99_us = at(0.99);
  c.max_us = us.back();
  double sum = 0.0;
  for (double x : us) sum += x;
  c.mean_us = sum / static_cast<double>(us.size());
  c.overruns = static_cast<long>(us.end() - std::upper_bound(us.begin(), us.end(), period_s * 1e6));
  return c;
}

ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal,
                           std::span<const executive::KnownPopup> popups, double inflation_m, const Planner& planner,
                           std::uint64_t seed) {
  std::vector<planner::Keepout> keepouts;
  keepouts.reserve(popups.size());
  for (const executive::KnownPopup& kp : popups) keepouts.push_back({kp.center_m, kp.radius_m});
  return planner::replan_around(map, model, from_m, goal, keepouts, inflation_m, planner, seed);
}

Result<FlightResult> fly(const Scenario& scenario, const FlightOptions& options, const Planner& planner) {
  if (auto bad = options.exec.validate()) return Error{scenario.source, "uav." + *bad};
  const auto wall0 = std::chrono::steady_clock::now();
  const Map& map = scenario.map;
  const Grid& grid = map.grid();
  const CostModel model = scenario.cost_model();
  FlightResult r;

  const PlanAnswer plan = planner(map, model, scenario.start, scenario.goal, options.seed);
  if (plan.cells.empty()) return Error{scenario.source, "the global planner found no path: " + plan.message};
  r.global_path = plan.cells;
  r.key_nodes = key_nodes(grid, plan.cells);
  r.plan_metrics = path_metrics(map, model, plan.cells);
  r.plan_ms = plan.runtime_ms;

  executive::ExecutiveConfig ec = options.exec;
  // The executive must be able to hold every pop-up the scenario can show it.
  ec.popup_capacity = std::max(ec.popup_capacity, static_cast<int>(scenario.popups.size()));
  const double dt = ec.idwa.control_period_s;
  const double inflation = options.popup_inflation_m >= 0 ? options.popup_inflation_m : ec.idwa.safety_radius_m;
  const double max_time = options.max_time_s > 0
                              ? options.max_time_s
                              : 4.0 * r.plan_metrics.cost.length_km * 1000.0 / ec.limits.v_max_mps +
                                    (ec.max_replans + 1) * ec.block_timeout_s + 120.0;

  Executive exec(map, ec);
  ThreatField truth(map, std::max<int>(1, static_cast<int>(scenario.popups.size())));
  std::vector<Vec2> nodes = path_points(grid, r.key_nodes);
  exec.set_path(nodes);

  VehicleState init;
  init.position_m = grid.center(scenario.start);
  // Take off facing the first key node, at rest.
  if (nodes.size() > 1) {
    const Vec2 d = nodes[1] - nodes[0];
    init.heading_rad = std::atan2(d.y, d.x);
  }
  VehicleModel vehicle(ec.limits, init);

  for (const Popup& p : scenario.popups) r.popups.push_back({p.name, p.appear_s, -1.0, false, {}});
  std::vector<bool> appeared(scenario.popups.size(), false);

  const auto steps = static_cast<long>(std::ceil(max_time / dt));
  r.samples.reserve(static_cast<std::size_t>(std::min<long>(steps, 2'000'000)) + 1);
  Sample s0;
  s0.state = init;
  s0.clearance_m = truth.nearest(init.position_m).distance_m;
  r.samples.push_back(s0);
  std::vector<double> cycle_us;
  cycle_us.reserve(r.samples.capacity());
  std::vector<double> subpath_end{0.0};
  double terminal_hold_since = -1.0;
  r.min_clearance_m = kInf;
  r.min_terrain_clearance_m = kInf;
  r.min_popup_clearance_m = kInf;
  r.end_reason = "time limit";

  int last_subpath = 0;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const VehicleState& now = vehicle.state();
    // Pop-ups appear at their time, unless the vehicle is too close to dodge them.
    for (std::size_t i = 0; i < scenario.popups.size(); ++i) {
      const Popup& p = scenario.popups[i];
      if (appeared[i] || t + 1e-9 < p.appear_s) continue;
      if (distance(now.position_m, p.center_m) < p.radius_m + options.popup_guard_m) {
        r.popups[i].deferred = true;
        continue;
      }
      appeared[i] = true;
      r.popups[i].appeared_s = t;
      r.popups[i].vehicle_m = now.position_m;
      truth.set_popup(static_cast<int>(i), p.center_m, p.radius_m);
      exec.report_popup(static_cast<std::int32_t>(i), p.center_m, p.radius_m);
    }

    ExecutiveInputs in;
    in.now_s = t;
    in.has_state = true;
    in.state = now;
    in.state_stamp_s = t;
    const auto c0 = std::chrono::steady_clock::now();
    const executive::ExecutiveOutput& out = exec.step(in);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count();
    cycle_us.push_back(us);

    if (out.replan_requested) {
      // The mission planner's role, instantly in simulated time: a new path from the cell the
      // vehicle is in, the known pop-ups closed.
      const executive::ReplanRequest& req = exec.replan_request();
      ReplanEvent ev;
      ev.t_s = t;
      ev.reason = req.reason;
      const ReplanAnswer a = replan_around(map, model, req.from_m, scenario.goal, exec.known_popups(), inflation, planner,
                                           options.seed + static_cast<std::uint64_t>(exec.replans()));
      ev.from = a.from;
      ev.planner_ms = a.plan.runtime_ms;
      if (a.plan.cells.empty()) {
        ev.message = a.plan.message;
        exec.path_unavailable();
      } else {
        ev.ok = true;
        ev.cells = a.plan.cells;
        exec.set_path(path_points(grid, key_nodes(grid, a.plan.cells)));
      }
      r.replan_events.push_back(std::move(ev));
    }

    // The flight ends on the tick the executive says so: the record's last row is the state it
    // judged, so total_time_s is the arrival time and the sub-path times add up to it.
    if (out.mode == Mode::arrived || out.mode == Mode::aborted) {
      while (last_subpath < out.subpath) {
        subpath_end.push_back(t);
        ++last_subpath;
      }
      r.reached = out.mode == Mode::arrived;
      r.end_reason = r.reached ? "arrived" : "aborted";
      break;
    }

    const Vec2 before = vehicle.state().position_m;
    vehicle.step(out.command, dt);
    const VehicleState& after = vehicle.state();
    Sample smp;
    smp.t_s = t + dt;
    smp.state = after;
    smp.subpath = out.subpath;
    smp.mode = out.mode;
    smp.reason = out.reason;
    smp.fallback = out.idwa.fallback;
    smp.cycle_us = us;
    const Proximity terrain = truth.nearest_along(before, after.position_m, kInf, kMaskTerrain);
    const Proximity popup = truth.nearest_along(before, after.position_m, kInf, kMaskPopups);
    smp.clearance_m = std::min(terrain.distance_m, popup.distance_m);
    smp.violation = terrain.contact || popup.contact;
    r.min_terrain_clearance_m = std::min(r.min_terrain_clearance_m, terrain.distance_m);
    if (popup.kind == ThreatKind::popup) r.min_popup_clearance_m = std::min(r.min_popup_clearance_m, popup.distance_m);
    r.min_clearance_m = std::min(r.min_clearance_m, smp.clearance_m);
    if (smp.violation) ++r.violations;
    r.samples.push_back(smp);
    while (last_subpath < out.subpath) {
      subpath_end.push_back(t);
      ++last_subpath;
    }

    const bool terminal_hold = out.mode == Mode::holding && (out.reason == Reason::no_path || out.reason == Reason::replan_limit);
    if (terminal_hold) {
      if (terminal_hold_since < 0) terminal_hold_since = t;
      if (t - terminal_hold_since >= options.hold_settle_s) {
        r.end_reason = std::string("holding: ") + executive::to_string(out.reason);
        if (!r.replan_events.empty() && !r.replan_events.back().ok) r.end_reason += " (" + r.replan_events.back().message + ")";
        break;
      }
    } else {
      terminal_hold_since = -1.0;
    }
  }
  r.end_mode = exec.last().mode;
  r.total_time_s = r.samples.back().t_s;
  for (std::size_t i = 1; i < subpath_end.size(); ++i) r.subpath_times_s.push_back(subpath_end[i] - subpath_end[i - 1]);
  std::vector<Vec2> pts;
  pts.reserve(r.samples.size());
  for (const Sample& s : r.samples) pts.push_back(s.state.position_m);
  r.cost = model.polyline(pts);
  r.replans = exec.replans();
  r.cycle = cycle_stats(std::move(cycle_us), dt);
  r.limits = ec.limits;
  r.idwa = exec.idwa().counters();
  r.exec = exec.counters();
  r.vehicle_clamps = vehicle.clamped_commands();
  r.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

std::string trajectory_csv(const FlightResult& r) {
  std::ostringstream o;
  o.precision(10);
  o << "t_s,x_m,y_m,heading_rad,v_mps,omega_radps,subpath,mode,clearance_m\n";
  for (const Sample& s : r.samples) {
    o << s.t_s << ',' << s.state.position_m.x << ',' << s.state.position_m.y << ',' << s.state.heading_rad << ','
      << s.state.v_mps << ',' << s.state.omega_radps << ',' << s.subpath << ',' << executive::to_string(s.mode) << ','
      << s.clearance_m << '\n';
  }
  return o.str();
}

std::string summary_json(const Scenario& scenario, const FlightResult& r, std::uint64_t seed) {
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
               {"cells", cells(r.global_path)}, {"key_nodes", cells(r.key_nodes)}};
  Json pops = Json::array();
  for (const PopupEvent& p : r.popups) {
    pops.push_back({{"name", p.name}, {"scheduled_s", p.scheduled_s}, {"appeared_s", p.appeared_s >= 0 ? Json(p.appeared_s) : Json(nullptr)},
                    {"deferred", p.deferred}});
  }
  j["popups"] = pops;
  Json reps = Json::array();
  for (const ReplanEvent& e : r.replan_events) {
    reps.push_back({{"t_s", e.t_s}, {"reason", executive::to_string(e.reason)}, {"from", e.from ? Json{e.from->row, e.from->col} : Json(nullptr)},
                    {"ok", e.ok}, {"message", e.message}, {"cells", cells(e.cells)}});
  }
  j["replan_events"] = reps;
  j["cycle_time_us"] = {{"cycles", r.cycle.cycles}, {"overruns", r.cycle.overruns}, {"p50", r.cycle.p50_us}, {"p99", r.cycle.p99_us}, {"max", r.cycle.max_us}, {"mean", r.cycle.mean_us}};
  j["idwa"] = {{"cycles", r.idwa.cycles}, {"fallbacks", r.idwa.fallbacks}, {"candidates", r.idwa.candidates},
               {"rejected_safety", r.idwa.rejected_safety}, {"rejected_braking", r.idwa.rejected_braking},
               {"queries", r.idwa.queries}};
  j["vehicle_clamps"] = r.vehicle_clamps;
  j["wall_ms"] = r.wall_ms;
  return j.dump(2) + "\n";
}

}  // namespace hexnav::flight
