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
#include "hexnav/flight/loop.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/mission_planner/fleet.hpp"
#include "hexnav/rt/percentiles.hpp"

namespace hexnav::flight {

namespace {

using executive::Executive;
using executive::ExecutiveInputs;
}  // namespace

InProcessFlight::InProcessFlight() = default;
InProcessFlight::~InProcessFlight() = default;
InProcessFlight::InProcessFlight(InProcessFlight&&) noexcept = default;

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

namespace {

std::vector<planner::Keepout> keepouts_of(std::span<const executive::KnownPopup> popups) {
  std::vector<planner::Keepout> keepouts;
  keepouts.reserve(popups.size());
  for (const executive::KnownPopup& kp : popups) keepouts.push_back({kp.center_m, kp.radius_m});
  return keepouts;
}

}  // namespace

ReplanAnswer replan_around(const planner::CellGraph& graph, Vec2 from_m, Cell goal,
                           std::span<const executive::KnownPopup> popups, double inflation_m, const Planner& planner,
                           std::uint64_t seed, double acceptance_radius_m) {
  return planner::replan_around(graph, from_m, goal, keepouts_of(popups), inflation_m, planner, seed, acceptance_radius_m);
}

ReplanAnswer replan_around(const Map& map, const CostModel& model, Vec2 from_m, Cell goal,
                           std::span<const executive::KnownPopup> popups, double inflation_m, const Planner& planner,
                           std::uint64_t seed, double acceptance_radius_m) {
  return planner::replan_around(map, model, from_m, goal, keepouts_of(popups), inflation_m, planner, seed, acceptance_radius_m);
}

ReplanEvent answer_replan(Executive& exec, const Map& map, const CostModel& model, Cell goal, double inflation_m,
                          const Planner& planner, std::uint64_t seed, double t_s) {
  const planner::CellGraph graph(map, model);
  return answer_replan(exec, graph, goal, inflation_m, planner, seed, t_s);
}

ReplanEvent answer_replan(Executive& exec, const planner::CellGraph& graph, Cell goal, double inflation_m,
                          const Planner& planner, std::uint64_t seed, double t_s) {
  const Map& map = graph.map();
  const executive::ReplanRequest& req = exec.replan_request();
  ReplanEvent ev;
  ev.t_s = t_s;
  ev.reason = req.reason;
  const ReplanAnswer a = replan_around(graph, req.from_m, goal, exec.known_popups(), inflation_m, planner, seed,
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
    // A path the executive refuses is counted in its counters and the flight flies on (the
    // DDS executive does the same with a GlobalPath it refuses).
    (void)exec.set_path(ev.key_nodes_m);
  }
  return ev;
}

// A vehicle flown in-process: its model and its executive beside the loop's LoopVehicle.
struct InProcessVehicle {
  InProcessVehicle(const Map& map, const executive::ExecutiveConfig& ec, const VehicleLimits& truth) : model(truth), exec(map, ec) {}
  VehicleModel model;
  Executive exec;
  int dropped = 0;  // replan requests left unanswered (FlightOptions::drop_replan_requests)
};

FlightResult InProcessFlight::finish(std::size_t i, std::chrono::steady_clock::time_point wall_start) {
  LoopVehicle& v = *loop->vehicles()[i];
  const Executive& exec = execs[i]->exec;
  return v.rec.finish({exec.last().mode, exec.replans(), exec.idwa().counters(), exec.counters(), v.model.clamped_commands(), wall_start});
}

std::uint64_t InProcessFlight::give_ways(std::size_t i) const { return execs[i]->exec.counters().give_ways; }

namespace {

// The loop's source for `hexnav fly`: every executive stepped in-process, the planner answering
// every replan at once (simulated time stands still). A fleet's executive sees the airborne
// vehicles' states of the same tick; the ground station's holds (FlightOptions::holds) reach it
// at their ticks.
class InProcessSource final : public CommandSource {
 public:
  InProcessSource(FlightLoop& loop, std::vector<std::unique_ptr<InProcessVehicle>>& execs, const Scenario& scenario,
                  const FlightOptions& o, const Planner& planner, double inflation_m, bool fleet, InProcessFlight& flight)
      : loop_(loop), execs_(execs), scenario_(scenario), o_(o), planner_(planner), inflation_m_(inflation_m), fleet_(fleet),
        flight_(flight) {
    others_.reserve(execs.size());
  }

  void publish(long, double t) override {
    // Pop-ups appear at their time (with popup_guard_m, not while the vehicle is that close).
    for (auto& v : loop_.vehicles()) {
      if (!v->airborne) continue;
      Executive& exec = execs_[v->index]->exec;
      v->rec.popups_due(t, v->model.state().position_m, [&](int i, const Popup& p) {
        exec.report_popup(static_cast<std::int32_t>(i), p.center_m, p.radius_m);
      });
    }
  }

  bool commands(long k, double t) override {
    const double dt = loop_.dt();
    // The sky as every executive of a fleet sees it this tick: the airborne vehicles' states.
    others_.clear();
    if (fleet_) {
      for (auto& v : loop_.vehicles()) {
        if (v->airborne) others_.push_back({v->id, v->model.state(), 0.0});
      }
    }
    for (auto& v : loop_.vehicles()) {
      if (!v->airborne) continue;
      InProcessVehicle& iv = *execs_[v->index];
      Executive& exec = iv.exec;
      const double tau = v->tau(k);
      for (const FlightOptions::Hold& h : o_.holds) {
        if (h.vehicle_id != v->id) continue;
        // A refused HOLD or RESUME (the flight has ended) is counted by the executive, as over DDS.
        if (t + 1e-9 >= h.from_s && t + 1e-9 - dt < h.from_s) (void)exec.command(executive::FlightCommandKind::hold);
        if (t + 1e-9 >= h.to_s && t + 1e-9 - dt < h.to_s) (void)exec.command(executive::FlightCommandKind::resume);
      }
      for (executive::OtherVehicle& ov : others_) ov.stamp_s = tau;
      ExecutiveInputs in;
      in.now_s = tau;
      in.has_state = true;
      in.state = v->model.state();
      in.state_stamp_s = tau;
      in.others = others_;
      const auto c0 = std::chrono::steady_clock::now();
      const executive::ExecutiveOutput& out = exec.step(in);
      Command c;
      c.cycle_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count();
      c.rates = out.command;
      c.mode = out.mode;
      c.reason = out.reason;
      c.subpath = out.subpath;
      c.fallback = out.idwa.fallback;
      v->take(c);
      if (out.replan_requested && iv.dropped < o_.drop_replan_requests) {
        ++iv.dropped;  // lost: no answer
      } else if (out.replan_requested) {
        // The mission planner's role, instantly in simulated time: a new path from the cell the
        // vehicle is in, the known pop-ups closed.
        const auto seed = v->seed + static_cast<std::uint64_t>(exec.replan_request().id);
        v->rec.replan(answer_replan(exec, graph(), v->scenario.goal, inflation_m_, planner_, seed, tau));
      }
    }
    return true;
  }

 private:
  // The mission's cell graph (its map under its threats, every vehicle's), built at the first
  // replan of the flight and kept for the others, as the planner service keeps a mission's.
  const planner::CellGraph& graph() {
    if (!flight_.graph) {
      flight_.graph = std::make_unique<const planner::CellGraph>(scenario_.map, scenario_.cost_model());
      ++flight_.graphs_built;
    }
    return *flight_.graph;
  }

  FlightLoop& loop_;
  std::vector<std::unique_ptr<InProcessVehicle>>& execs_;
  const Scenario& scenario_;
  const FlightOptions& o_;
  const Planner& planner_;
  double inflation_m_;
  bool fleet_;
  InProcessFlight& flight_;
  std::vector<executive::OtherVehicle> others_;
};

}  // namespace

Result<FlightResult> fly(const Scenario& scenario, const FlightOptions& options, const Planner& planner) {
  if (const Result<void> ok = options.exec.validate(); !ok.ok()) return Error{scenario.source, "uav." + ok.error().to_string(), ok.error().kind};
  const auto wall0 = std::chrono::steady_clock::now();
  const Plan plan = planner(scenario.map, scenario.cost_model(), scenario.start, scenario.goal, options.seed);
  if (plan.cells.empty()) return Error{scenario.source, "the global planner found no path: " + plan.message};
  InProcessFlight f = fly_in_process(scenario, options, planner, {plan}, false);
  if (f.error) return *f.error;
  return f.finish(0, wall0);
}

InProcessFlight fly_in_process(const Scenario& scenario, const FlightOptions& options, const Planner& planner,
                               const std::vector<Plan>& plans, bool fleet) {
  InProcessFlight f;
  executive::ExecutiveConfig ec = options.exec;
  // The executive must be able to hold every pop-up the scenario can show it.
  ec.popup_capacity = std::max(ec.popup_capacity, static_cast<int>(scenario.popups.size()));
  const double inflation = options.popup_inflation_m >= 0 ? options.popup_inflation_m : ec.idwa.safety_radius_m;
  // The simulated vehicles: the executives' limits unless the scenario's true_vehicle: differs.
  const Result<VehicleLimits> truth = true_vehicle_limits(scenario, ec.limits);
  if (!truth) {
    f.error = truth.error();
    return f;
  }
  f.loop = std::make_unique<FlightLoop>(fleet ? scenario.separation_m : 0.0);
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const Plan& pa = plans[i];
    f.execs.push_back(std::make_unique<InProcessVehicle>(scenario.map, ec, *truth));
    InProcessVehicle& iv = *f.execs.back();
    LoopVehicle& v = f.loop->add(std::make_unique<LoopVehicle>(scenario, fleet ? std::optional<std::size_t>(i) : std::nullopt, ec,
                                                                options.popup_guard_m, options.hold_settle_s, iv.model));
    v.seed = fleet ? planner::member_seed(options.seed, i) : options.seed;
    v.rec.set_plan(pa.cells, pa.runtime_ms, pa.gap_pct(), pa.flown, pa.flown_why, pa.optimum_turns);
    if (fleet) iv.exec.set_fleet(v.id, scenario.separation_m);
    (void)iv.exec.set_path(v.rec.key_node_points());  // refused: counted, as a replan's path (above)
  }
  f.loop->launch(options.max_time_s);
  InProcessSource source(*f.loop, f.execs, scenario, options, planner, inflation, fleet, f);
  f.loop->run(source);
  return f;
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
