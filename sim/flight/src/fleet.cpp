#include "hexnav/flight/fleet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "hexnav/common/files.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/flight/loop.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/flight/report.hpp"
#include "hexnav/viz/map_svg.hpp"

namespace hexnav::flight {


bool FleetResult::all_reached() const {
  return std::all_of(vehicles.begin(), vehicles.end(), [](const FleetVehicleResult& v) { return v.flight.reached; });
}

int FleetResult::violations() const {
  int n = 0;
  for (const FleetVehicleResult& v : vehicles) n += v.flight.violations;
  return n;
}

double FleetTruth::closest_approach(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, double* u_out) {
  return flight::closest_approach(a0, a1, b0, b1, u_out);
}

Result<FleetResult> fly_fleet(const Scenario& scenario, const FlightOptions& options, const Planner& planner) {
  if (const Result<void> ok = options.exec.validate(); !ok.ok()) return Error{scenario.source, "uav." + ok.error().to_string(), ok.error().kind};
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<planner::FleetMember> members;
  for (const FleetVehicle& v : scenario.vehicles) members.push_back({v.start, v.goal, v.launch_s});
  planner::FleetPlanOptions po;
  po.speed_mps = options.exec.limits.v_max_mps;
  po.separation_m = scenario.separation_m;
  const planner::FleetPlan plan = planner::plan_fleet(scenario.map, scenario.cost_model(), members, po, planner, options.seed);
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
    if (plan.plans[i].cells.empty()) {
      return Error{scenario.source,
                   "vehicle " + std::to_string(scenario.vehicles[i].id) + ": the global planner found no path: " + plan.plans[i].message};
    }
  }
  InProcessFlight f = fly_in_process(scenario, options, planner, plan.plans, true);
  if (f.error) return *f.error;

  FleetResult fr;
  for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
    const LoopVehicle& lv = *f.loop->vehicles()[i];
    FleetVehicleResult v;
    v.id = lv.id;
    v.launch_s = lv.launch_s;
    v.seed = lv.seed;
    v.give_ways = f.give_ways(i);
    v.shared_cells = plan.shared[i];
    v.flight = f.finish(i, wall0);
    fr.vehicles.push_back(std::move(v));
  }
  fill_truth(fr, *f.loop);
  fr.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count();
  return fr;
}

void fill_truth(FleetResult& fr, const FlightLoop& loop) {
  fr.separation_m = loop.separation_m();
  fr.min_separation_m = loop.min_separation_m();
  fr.separation_violations = loop.separation_violations();
  fr.closest = loop.closest();
  fr.mission_time_s = loop.mission_time_s();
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
