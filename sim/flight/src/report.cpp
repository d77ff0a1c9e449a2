#include "hexnav/flight/report.hpp"

#include <cmath>
#include <system_error>

#include <fmt/format.h>

#include "hexnav/common/files.hpp"
#include "hexnav/viz/chart_svg.hpp"
#include "hexnav/viz/map_svg.hpp"

namespace hexnav::flight {

namespace {

// v with `decimals` digits after the point, as printf's %.*f.
std::string fixed(double v, int decimals = 1) { return fmt::format("{:.{}f}", v, decimals); }

std::vector<Vec2> positions(const FlightResult& r) {
  std::vector<Vec2> p;
  p.reserve(r.samples.size());
  for (const Sample& s : r.samples) p.push_back(s.state.position_m);
  return p;
}

// "1 replan", "2 replans", "0 violations".
std::string count_of(long n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

}  // namespace

std::string flight_svg(const Scenario& scenario, const FlightResult& r) {
  viz::MapSvgOptions o;
  o.title = scenario.name + ": ICACO path and IDWA flight (" + (r.reached ? "reached" : "not reached") + ", " +
            count_of(r.violations, "violation") + ", " + count_of(r.replans, "replan") + ")";
  viz::PathLayer plan;
  plan.cells = r.global_path;
  plan.label = "ICACO path (F " + fixed(r.plan_metrics.cost.cost, 2) + ")";
  plan.color = "#0072B2";
  o.paths.push_back(plan);
  for (std::size_t i = 0; i < r.replan_events.size(); ++i) {
    const ReplanEvent& e = r.replan_events[i];
    if (!e.ok) continue;
    viz::PathLayer rp;
    rp.cells = e.cells;
    rp.label = "replan " + std::to_string(i + 1) + " at " + fixed(e.t_s) + " s";
    rp.color = "#56B4E9";
    rp.dashed = true;
    rp.key_nodes = false;
    o.paths.push_back(rp);
  }
  viz::PolylineLayer traj;
  traj.points_m = positions(r);
  traj.label = "ICACO-IDWA flight (F " + fixed(r.cost.cost, 2) + ", " + fixed(r.total_time_s) + " s)";
  traj.color = "#D55E00";
  traj.width_px = 2.0;
  o.polylines.push_back(traj);
  viz::MarkerLayer appear;
  // The pop-up's disk already carries its name and scheduled time; the dot gets the pop-up's
  // number (its place in the scenario), so the two labels do not overlap when the vehicle is near
  // it, and the actual time only when it differs (a pop-up the guard deferred).
  appear.label = "vehicle when pop-up k appeared";
  appear.color = "#CC79A7";
  for (std::size_t k = 0; k < r.popups.size(); ++k) {
    const PopupEvent& p = r.popups[k];
    if (p.appeared_s < 0) continue;
    appear.points_m.push_back(p.vehicle_m);
    const bool late = k < scenario.popups.size() && std::abs(p.appeared_s - scenario.popups[k].appear_s) > 0.05;
    appear.texts.push_back(std::to_string(k + 1) + (late ? " @ " + fixed(p.appeared_s) + " s" : ""));
  }
  if (!appear.points_m.empty()) o.markers.push_back(appear);
  // Only the pop-ups that did appear, drawn as such; the others are in summary.json.
  Scenario shown = scenario;
  shown.popups.clear();
  for (std::size_t i = 0; i < r.popups.size() && i < scenario.popups.size(); ++i) {
    if (r.popups[i].appeared_s >= 0) shown.popups.push_back(scenario.popups[i]);
  }
  o.popups_as_appeared = true;
  return viz::render_map_svg(shown, o);
}

namespace {

std::string time_chart(const FlightResult& r, const std::string& title, const std::string& y_label, double scale,
                       bool speed, double lo_limit, double hi_limit) {
  viz::Series s;
  s.label = speed ? "speed" : "turn rate";
  s.color = "#D55E00";
  s.width_px = 1.5;
  viz::Series lo;
  viz::Series hi;
  lo.label = speed ? "v_min" : "-omega_max";
  hi.label = speed ? "v_max" : "omega_max";
  lo.color = hi.color = "#999999";
  lo.dashed = hi.dashed = true;
  lo.width_px = hi.width_px = 1.0;
  // A flight has ~10^4 samples; about 2000 points per line are plenty on screen.
  const std::size_t stride = std::max<std::size_t>(1, r.samples.size() / 2000);
  for (std::size_t i = 0; i < r.samples.size(); i += stride) {
    const Sample& m = r.samples[i];
    s.x.push_back(m.t_s);
    s.y.push_back((speed ? m.state.v_mps : m.state.omega_radps) * scale);
  }
  const double t_end = r.samples.empty() ? 0.0 : r.samples.back().t_s;
  lo.x = hi.x = {0.0, t_end};
  lo.y = {lo_limit * scale, lo_limit * scale};
  hi.y = {hi_limit * scale, hi_limit * scale};
  viz::ChartOptions o;
  o.title = title;
  o.x_label = "time (s)";
  o.y_label = y_label;
  o.height_px = 360;
  const std::vector<viz::Series> series{s, lo, hi};
  return viz::render_line_chart_svg(series, o);
}

}  // namespace

std::string speed_svg(const Scenario& scenario, const FlightResult& r) {
  const VehicleLimits& lim = r.limits;
  return time_chart(r, scenario.name + ": UAV speed (Fig. 12)", "speed (m/s)", 1.0, true, lim.v_min_mps, lim.v_max_mps);
}

std::string turn_rate_svg(const Scenario& scenario, const FlightResult& r) {
  const VehicleLimits& lim = r.limits;
  return time_chart(r, scenario.name + ": UAV turn rate (Fig. 11)", "turn rate (deg/s)", 180.0 / 3.14159265358979323846,
                    false, -lim.omega_max_radps, lim.omega_max_radps);
}

std::string flight_text(const Scenario& scenario, const FlightResult& r) {
  std::string o = fmt::format("{}: {} ({})\n", scenario.name, r.reached ? "reached the goal" : "did not reach the goal", r.end_reason);
  o += fmt::format("  global path  F {:.2f}, {:.2f} km, {} turns, {} key nodes, planned in {:.1f} ms\n", r.plan_metrics.cost.cost,
                   r.plan_metrics.cost.length_km, r.plan_metrics.turns, r.key_nodes.size(), r.plan_ms);
  o += fmt::format("  flown        F {:.2f} ({:.2f} km, threat {:.2f}), {:.1f} s\n", r.cost.cost, r.cost.length_km, r.cost.threat,
                   r.total_time_s);
  o += fmt::format("  sub-paths    {:.1f} s\n", fmt::join(r.subpath_times_s, ", "));
  o += fmt::format("  clearance    min {:.1f} m (terrain {:.1f} m", r.min_clearance_m, r.min_terrain_clearance_m);
  if (std::isfinite(r.min_popup_clearance_m)) o += fmt::format(", pop-ups {:.1f} m", r.min_popup_clearance_m);
  o += fmt::format("), violations {}\n", r.violations);
  int appeared = 0;
  for (const PopupEvent& p : r.popups) appeared += p.appeared_s >= 0 ? 1 : 0;
  o += fmt::format("  pop-ups      {} of {} appeared; replans {}\n", appeared, r.popups.size(), r.replans);
  if (r.incursions > 0) {
    o += fmt::format("  incursions   {} (appeared on the vehicle or too close to stop): {:.1f} s inside, max depth {:.0f} m\n",
                     r.incursions, r.incursion_time_s, r.incursion_max_depth_m);
  }
  o += fmt::format("  executive    {} cycles, p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us, {} overruns; IDWA fallbacks {}\n", r.cycle.cycles,
                   r.cycle.p50_us, r.cycle.p99_us, r.cycle.max_us, r.cycle.overruns, r.idwa.fallbacks);
  const double speedup = r.wall_ms > 0 ? r.total_time_s * 1000.0 / r.wall_ms : 0.0;
  o += fmt::format("  simulated    {:.1f} s in {:.0f} ms wall ({:.0f}x real time)\n", r.total_time_s, r.wall_ms, speedup);
  return o;
}

std::string outputs_text(const std::filesystem::path& dir) {
  return "  wrote        " + dir.string() + "/{trajectory.csv, summary.json, flight.svg, speed.svg, turn_rate.svg}\n";
}

Result<bool> write_flight_outputs(const std::filesystem::path& dir, const Scenario& scenario, const FlightResult& r,
                                  std::uint64_t seed, std::string_view summary_extra_json) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir.string(), "cannot create the directory: " + ec.message()};
  const std::pair<const char*, std::string> files[] = {
      {"trajectory.csv", trajectory_csv(r, scenario.origin)},
      {"summary.json", summary_json(scenario, r, seed, summary_extra_json)},
      {"flight.svg", flight_svg(scenario, r)},
      {"speed.svg", speed_svg(scenario, r)},
      {"turn_rate.svg", turn_rate_svg(scenario, r)},
  };
  for (const auto& [name, content] : files) {
    if (auto w = write_file_atomic(dir / name, content); !w) return w.error();
  }
  return true;
}

}  // namespace hexnav::flight
