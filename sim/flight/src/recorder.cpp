#include "hexnav/flight/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hexnav/common/path.hpp"

namespace hexnav::flight {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using executive::Mode;
using executive::Reason;
}  // namespace

PopupSchedule::PopupSchedule(std::span<const Popup> popups, double guard_m)
    : popups_(popups.begin(), popups.end()), appeared_(popups.size(), false), guard_m_(guard_m) {
  events_.reserve(popups.size());
  for (const Popup& p : popups_) events_.push_back({p.name, p.appear_s, -1.0, false, {}, false, 0.0, 0.0});
}

FlightRecorder::FlightRecorder(const Scenario& scenario, const executive::ExecutiveConfig& config, double popup_guard_m,
                               double hold_settle_s)
    : scenario_(scenario),
      config_(config),
      dt_(config.idwa.control_period_s),
      hold_settle_s_(hold_settle_s),
      truth_(scenario.map, std::max<int>(1, static_cast<int>(scenario.popups.size()))),
      schedule_(scenario.popups, popup_guard_m) {
  r_.min_clearance_m = kInf;
  r_.min_terrain_clearance_m = kInf;
  r_.min_popup_clearance_m = kInf;
  r_.end_reason = "time limit";
}

void FlightRecorder::set_plan(std::vector<Cell> cells, double runtime_ms, std::optional<double> gap_pct, std::string flown,
                              std::string flown_why, std::optional<int> optimum_turns) {
  r_.plan_gap_pct = gap_pct;
  r_.plan_flown = std::move(flown);
  r_.plan_flown_why = std::move(flown_why);
  r_.plan_optimum_turns = optimum_turns;
  const Grid& grid = scenario_.map.grid();
  r_.key_nodes = hexnav::key_nodes(grid, cells);
  r_.plan_metrics = path_metrics(scenario_.map, scenario_.cost_model(), cells);
  r_.plan_ms = runtime_ms;
  r_.global_path = std::move(cells);
}

std::vector<Vec2> FlightRecorder::key_node_points() const { return path_points(scenario_.map.grid(), r_.key_nodes); }

VehicleState FlightRecorder::take_off_state() const {
  VehicleState init;
  init.position_m = scenario_.map.grid().center(scenario_.start);
  const std::vector<Vec2> nodes = key_node_points();
  if (nodes.size() > 1) {
    const Vec2 d = nodes[1] - nodes[0];
    init.heading_rad = std::atan2(d.y, d.x);
  }
  return init;
}

double FlightRecorder::time_limit_s(double max_time_s) const {
  if (max_time_s > 0) return max_time_s;
  return 4.0 * r_.plan_metrics.cost.length_km * 1000.0 / config_.limits.v_max_mps +
         (config_.max_replans + 1) * config_.block_timeout_s + 120.0;
}

long FlightRecorder::max_ticks(double max_time_s) const { return static_cast<long>(std::ceil(time_limit_s(max_time_s) / dt_)); }

void FlightRecorder::start(const VehicleState& initial, long ticks) {
  r_.samples.clear();
  r_.samples.reserve(static_cast<std::size_t>(std::min<long>(ticks, 2'000'000)) + 1);
  Sample s0;
  s0.state = initial;
  s0.clearance_m = truth_.nearest(initial.position_m).distance_m;
  r_.samples.push_back(s0);
  cycle_us_.reserve(r_.samples.capacity());
}

bool FlightRecorder::appears_on_vehicle(Vec2 vehicle_m, const Popup& p) const {
  const double v = r_.samples.empty() ? 0.0 : r_.samples.back().state.v_mps;
  const double stop_m = v * v / (2.0 * config_.limits.decel_mps2) + v * dt_;
  return distance(vehicle_m, p.center_m) - p.radius_m < stop_m;
}

void FlightRecorder::track_incursions(const VehicleState& after) {
  const double v = after.v_mps;
  const double stop_m = v * v / (2.0 * config_.limits.decel_mps2);
  for (std::size_t k = 0; k < incursions_.size();) {
    const int i = incursions_[k];
    const Popup& p = scenario_.popups[static_cast<std::size_t>(i)];
    PopupEvent& e = schedule_.event(static_cast<std::size_t>(i));
    const double out_m = distance(after.position_m, p.center_m) - p.radius_m;
    if (out_m < 0) {
      e.inside_s += dt_;
      e.max_depth_m = std::max(e.max_depth_m, -out_m);
    }
    if (out_m >= stop_m) {
      // Out, and it could stop short of the disk: from now on the pop-up is a known threat.
      truth_.set_popup(i, p.center_m, p.radius_m);
      incursions_.erase(incursions_.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      ++k;
    }
  }
}

void FlightRecorder::close_subpaths(double t, int subpath) {
  while (last_subpath_ < subpath) {
    subpath_end_.push_back(t);
    ++last_subpath_;
  }
}

bool FlightRecorder::decided(double t, Mode mode, int subpath) {
  // The flight ends on the tick the executive says so: the record's last row is the state it
  // judged, so total_time_s is the arrival time and the sub-path times add up to it.
  if (mode != Mode::arrived && mode != Mode::aborted) return false;
  close_subpaths(t, subpath);
  r_.reached = mode == Mode::arrived;
  r_.end_reason = r_.reached ? "arrived" : "aborted";
  return true;
}

bool FlightRecorder::flown(double t, Vec2 before, const VehicleState& after, const StepRecord& step) {
  Sample smp;
  smp.t_s = t + dt_;
  smp.state = after;
  smp.subpath = step.subpath;
  smp.mode = step.mode;
  smp.reason = step.reason;
  smp.fallback = step.fallback;
  smp.cycle_us = step.cycle_us;
  const Proximity terrain = truth_.nearest_along(before, after.position_m, kInf, kMaskTerrain);
  const Proximity popup = truth_.nearest_along(before, after.position_m, kInf, kMaskPopups);
  smp.clearance_m = std::min(terrain.distance_m, popup.distance_m);
  smp.violation = terrain.contact || popup.contact;
  // After the truth query: the period that leaves an incursion's disk is not a violation.
  if (!incursions_.empty()) track_incursions(after);
  r_.min_terrain_clearance_m = std::min(r_.min_terrain_clearance_m, terrain.distance_m);
  if (popup.kind == ThreatKind::popup) r_.min_popup_clearance_m = std::min(r_.min_popup_clearance_m, popup.distance_m);
  r_.min_clearance_m = std::min(r_.min_clearance_m, smp.clearance_m);
  if (smp.violation) ++r_.violations;
  r_.samples.push_back(smp);
  close_subpaths(t, step.subpath);

  // Holding with no way on (no path, replan limit, replans unanswered) for hold_settle_s without
  // a break ends it.
  const bool terminal_hold = step.mode == Mode::holding && (step.reason == Reason::no_path || step.reason == Reason::replan_limit ||
                                                            step.reason == Reason::replan_unanswered);
  if (!terminal_hold) {
    terminal_hold_since_ = -1.0;
    return false;
  }
  if (terminal_hold_since_ < 0) terminal_hold_since_ = t;
  if (t - terminal_hold_since_ < hold_settle_s_) return false;
  r_.end_reason = std::string("holding: ") + executive::to_string(step.reason);
  if (!r_.replan_events.empty() && !r_.replan_events.back().ok) r_.end_reason += " (" + r_.replan_events.back().message + ")";
  return true;
}

FlightResult FlightRecorder::finish(const FlightEnd& end) {
  FlightResult r = std::move(r_);
  r.end_mode = end.end_mode;
  r.total_time_s = r.samples.back().t_s;
  for (std::size_t i = 1; i < subpath_end_.size(); ++i) r.subpath_times_s.push_back(subpath_end_[i] - subpath_end_[i - 1]);
  std::vector<Vec2> pts;
  pts.reserve(r.samples.size());
  for (const Sample& s : r.samples) pts.push_back(s.state.position_m);
  r.cost = scenario_.cost_model().polyline(pts);
  r.popups = schedule_.events();
  for (const PopupEvent& e : r.popups) {
    if (!e.incursion) continue;
    ++r.incursions;
    r.incursion_time_s += e.inside_s;
    r.incursion_max_depth_m = std::max(r.incursion_max_depth_m, e.max_depth_m);
  }
  r.replans = end.replans;
  r.cycle = cycle_stats(std::move(cycle_us_), dt_);
  r.limits = config_.limits;
  r.idwa = end.idwa;
  r.exec = end.exec;
  r.vehicle_clamps = end.vehicle_clamps;
  r.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - end.wall_start).count();
  return r;
}

}  // namespace hexnav::flight
