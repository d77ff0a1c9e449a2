#include "hexnav/flight/fleet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "hexnav/common/files.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/flight/report.hpp"
#include "hexnav/viz/map_svg.hpp"

namespace hexnav::flight {

namespace {

using executive::Executive;
using executive::ExecutiveInputs;
using executive::ExecutiveOutput;
using executive::OtherVehicle;

// One vehicle of the loop. The recorder keeps a reference to `scenario`: slots never move.
struct Slot {
  Slot(const Scenario& fleet, std::size_t i, const executive::ExecutiveConfig& ec, const FlightOptions& o, const VehicleLimits& truth)
      : scenario(vehicle_scenario(fleet, i)),
        rec(scenario, ec, o.popup_guard_m, o.hold_settle_s),
        exec(scenario.map, ec),
        vehicle(truth) {}
  Scenario scenario;
  FlightRecorder rec;
  Executive exec;
  VehicleModel vehicle;
  int id = 0;
  double launch_s = 0.0;
  std::uint64_t seed = 0;
  long launch_tick = 0;
  long max_ticks = 0;
  bool launched = false;
  bool airborne = false;
  bool moved = false;  // flew the period of this tick
  int dropped = 0;
  ExecutiveOutput out;
  double cycle_us = 0.0;
  Vec2 before;
};

}  // namespace

bool FleetResult::all_reached() const {
  return std::all_of(vehicles.begin(), vehicles.end(), [](const FleetVehicleResult& v) { return v.flight.reached; });
}

int FleetResult::violations() const {
  int n = 0;
  for (const FleetVehicleResult& v : vehicles) n += v.flight.violations;
  return n;
}

double FleetTruth::closest_approach(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, double* u_out) {
  // The relative position r(u) = (a0 - b0) + u ((a1 - a0) - (b1 - b0)), u in [0, 1].
  const Vec2 r0 = a0 - b0;
  const Vec2 dr = (a1 - a0) - (b1 - b0);
  const double dd = dr.dot(dr);
  const double u = dd > 1e-18 ? std::clamp(-r0.dot(dr) / dd, 0.0, 1.0) : 0.0;
  if (u_out != nullptr) *u_out = u;
  return (r0 + dr * u).norm();
}

Result<FleetResult> fly_fleet(const Scenario& scenario, const FlightOptions& options, const Planner& planner) {
  if (auto bad = options.exec.validate()) return Error{scenario.source, "uav." + *bad};
  const auto wall0 = std::chrono::steady_clock::now();
  const Map& map = scenario.map;
  const CostModel model = scenario.cost_model();
  const std::size_t n = scenario.vehicles.size();

  executive::ExecutiveConfig ec = options.exec;
  ec.popup_capacity = std::max(ec.popup_capacity, static_cast<int>(scenario.popups.size()));
  const double dt = ec.idwa.control_period_s;
  const double inflation = options.popup_inflation_m >= 0 ? options.popup_inflation_m : ec.idwa.safety_radius_m;

  std::vector<planner::FleetMember> members;
  for (const FleetVehicle& v : scenario.vehicles) members.push_back({v.start, v.goal, v.launch_s});
  planner::FleetPlanOptions po;
  po.speed_mps = ec.limits.v_max_mps;
  po.separation_m = scenario.separation_m;
  const planner::FleetPlan plan = planner::plan_fleet(map, model, members, po, planner, options.seed);

  // The simulated vehicles: the executives' limits unless the scenario's true_vehicle: differs.
  const Result<VehicleLimits> truth = true_vehicle_limits(scenario, ec.limits);
  if (!truth) return truth.error();
  std::vector<std::unique_ptr<Slot>> slots;
  long end_tick = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const FleetVehicle& fv = scenario.vehicles[i];
    const planner::Plan& pa = plan.plans[i];
    if (pa.cells.empty()) {
      return Error{scenario.source, "vehicle " + std::to_string(fv.id) + ": the global planner found no path: " + pa.message};
    }
    auto s = std::make_unique<Slot>(scenario, i, ec, options, *truth);
    s->id = fv.id;
    s->launch_s = fv.launch_s;
    s->seed = planner::member_seed(options.seed, i);
    s->rec.set_plan(pa.cells, pa.runtime_ms, pa.gap_pct(), pa.flown, pa.flown_why, pa.optimum_turns);
    s->exec.set_fleet(fv.id, scenario.separation_m);
    s->exec.set_path(s->rec.key_node_points());
    const VehicleState init = s->rec.take_off_state();
    s->vehicle.reset(init);
    s->max_ticks = s->rec.max_ticks(options.max_time_s);
    s->launch_tick = static_cast<long>(std::ceil(fv.launch_s / dt - 1e-9));
    s->rec.start(init, s->max_ticks);
    end_tick = std::max(end_tick, s->launch_tick + s->max_ticks);
    slots.push_back(std::move(s));
  }

  FleetResult fr;
  fr.separation_m = scenario.separation_m;
  std::vector<ClosestApproach> pairs;  // i < j, index i * n + j
  pairs.resize(n * n);
  std::vector<bool> met(n * n, false);
  std::vector<OtherVehicle> others;
  others.reserve(n);
  double mission_end = 0.0;

  for (long k = 0; k < end_tick; ++k) {
    const double t = static_cast<double>(k) * dt;
    bool any = false;
    for (auto& s : slots) {
      if (!s->launched && k >= s->launch_tick) s->launched = s->airborne = true;
      s->moved = false;
      any = any || s->airborne || !s->launched;
    }
    if (!any) break;
    // The sky as every executive sees it this tick: the airborne vehicles' states.
    others.clear();
    for (auto& s : slots) {
      if (s->airborne) others.push_back({s->id, s->vehicle.state(), 0.0});
    }

    for (auto& s : slots) {
      if (!s->airborne) continue;
      const long local = k - s->launch_tick;
      const double tau = static_cast<double>(local) * dt;
      Executive& exec = s->exec;
      s->rec.popups_due(t, s->vehicle.state().position_m, [&](int i, const Popup& p) {
        exec.report_popup(static_cast<std::int32_t>(i), p.center_m, p.radius_m);
      });
      for (const FlightOptions::Hold& h : options.holds) {
        if (h.vehicle_id != s->id) continue;
        if (t + 1e-9 >= h.from_s && t + 1e-9 - dt < h.from_s) exec.command(executive::FlightCommandKind::hold);
        if (t + 1e-9 >= h.to_s && t + 1e-9 - dt < h.to_s) exec.command(executive::FlightCommandKind::resume);
      }
      for (OtherVehicle& o : others) o.stamp_s = tau;
      ExecutiveInputs in;
      in.now_s = tau;
      in.has_state = true;
      in.state = s->vehicle.state();
      in.state_stamp_s = tau;
      in.others = others;
      const auto c0 = std::chrono::steady_clock::now();
      s->out = exec.step(in);
      s->cycle_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - c0).count();
      s->rec.cycle(s->cycle_us);
      const ExecutiveOutput& out = s->out;
      if (out.replan_requested && s->dropped < options.drop_replan_requests) {
        ++s->dropped;
      } else if (out.replan_requested) {
        const auto seed = s->seed + static_cast<std::uint64_t>(exec.replan_request().id);
        s->rec.replan(answer_replan(exec, map, model, s->scenario.goal, inflation, planner, seed, tau));
      }
      if (s->rec.decided(tau, out.mode, out.subpath)) {
        s->airborne = false;  // arrived or aborted: it has left the sky
        mission_end = std::max(mission_end, t);
      }
    }

    for (auto& s : slots) {
      if (!s->airborne) continue;
      const long local = k - s->launch_tick;
      const double tau = static_cast<double>(local) * dt;
      s->before = s->vehicle.state().position_m;
      s->vehicle.step(s->out.command, dt);
      s->moved = true;
      const ExecutiveOutput& out = s->out;
      if (s->rec.flown(tau, s->before, s->vehicle.state(), {out.subpath, out.mode, out.reason, out.idwa.fallback, s->cycle_us}) ||
          local + 1 >= s->max_ticks) {
        s->airborne = false;
        mission_end = std::max(mission_end, t + dt);
      }
    }

    // Truth: every pair that flew this period, at the closest approach of their segments.
    for (std::size_t i = 0; i < n; ++i) {
      if (!slots[i]->moved) continue;
      for (std::size_t j = i + 1; j < n; ++j) {
        if (!slots[j]->moved) continue;
        const Vec2 a0 = slots[i]->before, a1 = slots[i]->vehicle.state().position_m;
        const Vec2 b0 = slots[j]->before, b1 = slots[j]->vehicle.state().position_m;
        double u = 0.0;
        const double d = FleetTruth::closest_approach(a0, a1, b0, b1, &u);
        fr.min_separation_m = std::min(fr.min_separation_m, d);
        if (d < scenario.separation_m) ++fr.separation_violations;
        ClosestApproach& c = pairs[i * n + j];
        met[i * n + j] = true;
        if (d < c.distance_m) {
          c = {slots[i]->id, slots[j]->id, t + u * dt, d, a0 + (a1 - a0) * u, b0 + (b1 - b0) * u};
        }
      }
    }
  }

  for (auto& s : slots) {
    FleetVehicleResult v;
    v.id = s->id;
    v.launch_s = s->launch_s;
    v.seed = s->seed;
    v.give_ways = s->exec.counters().give_ways;
    v.flight = s->rec.finish({s->exec.last().mode, s->exec.replans(), s->exec.idwa().counters(), s->exec.counters(),
                              s->vehicle.clamped_commands(), wall0});
    fr.vehicles.push_back(std::move(v));
  }
  for (std::size_t i = 0; i < n; ++i) fr.vehicles[i].shared_cells = plan.shared[i];
  for (std::size_t i = 0; i < n * n; ++i) {
    if (met[i]) fr.closest.push_back(pairs[i]);
  }
  std::sort(fr.closest.begin(), fr.closest.end(),
            [](const ClosestApproach& x, const ClosestApproach& y) { return x.distance_m < y.distance_m; });
  fr.mission_time_s = mission_end;
  fr.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
  return fr;
}

std::string fleet_summary_json(const Scenario& scenario, const FleetResult& r, std::uint64_t seed, std::string_view extra_json) {
  using Json = nlohmann::ordered_json;
  const auto fin = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json j;
  j["reached"] = r.all_reached();
  j["scenario"] = scenario.name;
  j["seed"] = seed;
  j["separation_m"] = r.separation_m;
  j["min_separation_m"] = fin(r.min_separation_m);
  j["separation_violations"] = r.separation_violations;
  j["violations"] = r.violations();
  j["mission_time_s"] = r.mission_time_s;
  Json vs = Json::array();
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    const FleetVehicleResult& v = r.vehicles[i];
    const Json one = Json::parse(summary_json(vehicle_scenario(scenario, i), v.flight, v.seed));
    Json e;
    e["id"] = v.id;
    e["launch_s"] = v.launch_s;
    e["shared_cells"] = v.shared_cells;
    e["give_ways"] = v.give_ways;
    for (auto it = one.begin(); it != one.end(); ++it) e[it.key()] = *it;
    vs.push_back(std::move(e));
  }
  j["vehicles"] = vs;
  Json cs = Json::array();
  for (const ClosestApproach& c : r.closest) {
    cs.push_back({{"a", c.a}, {"b", c.b}, {"t_s", c.t_s}, {"distance_m", c.distance_m},
                  {"a_m", {c.a_m.x, c.a_m.y}}, {"b_m", {c.b_m.x, c.b_m.y}}});
  }
  j["closest_approaches"] = cs;
  j["wall_ms"] = r.wall_ms;
  if (!extra_json.empty()) {
    const Json extra = Json::parse(extra_json);
    for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = *it;
  }
  return j.dump(2) + "\n";
}

std::string fleet_svg(const Scenario& scenario, const FleetResult& r) {
  viz::MapSvgOptions o;
  int reached = 0;
  for (const FleetVehicleResult& v : r.vehicles) reached += v.flight.reached ? 1 : 0;
  o.title = fmt::format("{}: {} vehicles, {} reached, min separation {:.0f} m ({} violations)", scenario.name, r.vehicles.size(),
                        reached, std::isfinite(r.min_separation_m) ? r.min_separation_m : 0.0, r.separation_violations);
  viz::MarkerLayer starts;
  starts.label = "vehicle start (id)";
  starts.color = "#009E73";
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    const FleetVehicleResult& v = r.vehicles[i];
    const std::string colour = viz::palette_color(i);
    viz::PathLayer plan;
    plan.cells = v.flight.global_path;
    plan.label = fmt::format("vehicle {} plan", v.id);
    plan.color = colour;
    plan.dashed = true;
    plan.key_nodes = false;
    plan.width_px = 1.0;
    o.paths.push_back(plan);
    viz::PolylineLayer traj;
    for (const Sample& s : v.flight.samples) traj.points_m.push_back(s.state.position_m);
    traj.label = fmt::format("vehicle {} ({}, {:.1f} s)", v.id, v.flight.reached ? "reached" : "not reached", v.flight.total_time_s);
    traj.color = colour;
    traj.width_px = 2.0;
    o.polylines.push_back(traj);
    starts.points_m.push_back(scenario.map.grid().center(scenario.vehicles[i].start));
    starts.texts.push_back(std::to_string(v.id));
  }
  o.markers.push_back(starts);
  viz::MarkerLayer close;
  close.label = "closest approaches";
  close.color = "#000000";
  for (std::size_t i = 0; i < r.closest.size() && i < 4; ++i) {
    const ClosestApproach& c = r.closest[i];
    close.points_m.push_back((c.a_m + c.b_m) * 0.5);
    close.texts.push_back(fmt::format("{}-{}: {:.0f} m @ {:.1f} s", c.a, c.b, c.distance_m, c.t_s));
  }
  if (!close.points_m.empty()) o.markers.push_back(close);
  o.popups_as_appeared = true;
  return viz::render_map_svg(scenario, o);
}

std::string fleet_text(const Scenario& scenario, const FleetResult& r) {
  std::string o = fmt::format("{}: {} vehicles, {} ({:.1f} s mission)\n", scenario.name, r.vehicles.size(),
                              r.all_reached() ? "every vehicle reached its goal" : "not every vehicle reached its goal",
                              r.mission_time_s);
  o += "  vehicle  launch_s  outcome                     time_s  flown_F  min_clear_m  violations  replans  p99_us\n";
  for (const FleetVehicleResult& v : r.vehicles) {
    const FlightResult& f = v.flight;
    o += fmt::format("  {:>7}  {:>8.1f}  {:<26}  {:>6.1f}  {:>7.2f}  {:>11.1f}  {:>10}  {:>7}  {:>6.1f}\n", v.id, v.launch_s,
                     f.end_reason.substr(0, 26), f.total_time_s, f.cost.cost, f.min_clearance_m, f.violations, f.replans,
                     f.cycle.p99_us);
  }
  o += fmt::format("  separation  min {:.1f} m (required {:.0f} m), violations {}\n",
                   std::isfinite(r.min_separation_m) ? r.min_separation_m : 0.0, r.separation_m, r.separation_violations);
  const double sim = r.mission_time_s;
  o += fmt::format("  simulated   {:.1f} s in {:.0f} ms wall ({:.0f}x real time)\n", sim, r.wall_ms, r.wall_ms > 0 ? sim * 1000.0 / r.wall_ms : 0.0);
  return o;
}

Result<bool> write_fleet_outputs(const std::filesystem::path& dir, const Scenario& scenario, const FleetResult& r,
                                 std::uint64_t seed, std::string_view summary_extra_json) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir.string(), "cannot create the directory: " + ec.message()};
  for (std::size_t i = 0; i < r.vehicles.size(); ++i) {
    const FleetVehicleResult& v = r.vehicles[i];
    if (auto w = write_flight_outputs(dir / ("vehicle-" + std::to_string(v.id)), vehicle_scenario(scenario, i), v.flight, v.seed); !w) {
      return w.error();
    }
  }
  if (auto w = write_file_atomic(dir / "summary.json", fleet_summary_json(scenario, r, seed, summary_extra_json)); !w) return w.error();
  if (auto w = write_file_atomic(dir / "flight.svg", fleet_svg(scenario, r)); !w) return w.error();
  return true;
}

}  // namespace hexnav::flight
