#pragma once

// The parts of a closed-loop flight that do not depend on how the executive is reached: the
// pop-up schedule, the truth record (clearance, violations, sub-paths, events) and the end
// rules. `hexnav fly` (flight.cpp, the executive in-process) and `hexnav-sim` (sim/hil, the
// executive over DDS) both fly through these, so the two give the same record for the same
// commands (docs/flight.md#the-loop).

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/common/threat_field.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/flight/flight.hpp"

namespace hexnav::flight {

// A scenario's pop-ups in time. Each appears at the first tick at or after its appear_s; with
// guard_m > 0 (off by default), not while the vehicle is then closer than radius + guard_m to
// its centre: it is deferred, tick by tick, until the vehicle is not (docs/flight.md#pop-ups).
class PopupSchedule {
 public:
  PopupSchedule(std::span<const Popup> popups, double guard_m);

  // Calls on_appear(index, popup) for every pop-up that appears at t with the vehicle at
  // vehicle_m, in scenario order, and records the appearance.
  template <class F>
  void due(double t, Vec2 vehicle_m, F&& on_appear) {
    for (std::size_t i = 0; i < popups_.size(); ++i) {
      const Popup& p = popups_[i];
      if (appeared_[i] || t + 1e-9 < p.appear_s) continue;
      if (guard_m_ > 0 && distance(vehicle_m, p.center_m) < p.radius_m + guard_m_) {
        events_[i].deferred = true;
        continue;
      }
      appeared_[i] = true;
      events_[i].appeared_s = t;
      events_[i].vehicle_m = vehicle_m;
      on_appear(static_cast<int>(i), p);
    }
  }

  std::size_t size() const { return popups_.size(); }
  bool appeared(std::size_t i) const { return appeared_[i]; }
  const std::vector<PopupEvent>& events() const { return events_; }
  PopupEvent& event(std::size_t i) { return events_[i]; }

 private:
  std::vector<Popup> popups_;
  std::vector<bool> appeared_;
  std::vector<PopupEvent> events_;
  double guard_m_;
};

// What the loop knows about one flown control period besides the vehicle's states.
struct StepRecord {
  int subpath = 0;
  executive::Mode mode = executive::Mode::idle;
  executive::Reason reason = executive::Reason::none;
  bool fallback = false;
  double cycle_us = 0.0;
};

// What only the loop's owner knows at the end.
struct FlightEnd {
  executive::Mode end_mode = executive::Mode::idle;  // the executive's last mode
  int replans = 0;                                    // replan requests made
  executive::IdwaCounters idwa;
  executive::ExecutiveCounters exec;
  long vehicle_clamps = 0;
  std::chrono::steady_clock::time_point wall_start;   // wall_ms is measured from here to finish()
};

// The truth record of one flight. It owns the truth ThreatField (obstacles, the boundary ring
// and the pop-ups that have appeared) and the pop-up schedule. The loop calls, per tick k at
// t = k * dt:
//   popups_due(t, ...)            pop-ups appearing now (then tell the executive)
//   cycle(us)                     the executive's step time
//   replan(event)                 when the step asked for a new path (after it is answered)
//   decided(t, mode, subpath)     true: the executive says arrived or aborted, the flight ends
//                                 before the vehicle moves again
//   flown(t, before, after, rec)  the period [t, t + dt] was flown; true: a terminal hold ended it
// and finish() once the loop is over. The scenario must outlive the recorder.
class FlightRecorder {
 public:
  // config: the executive configuration flown (limits, control period, replanning budget).
  FlightRecorder(const Scenario& scenario, const executive::ExecutiveConfig& config, double popup_guard_m,
                 double hold_settle_s);

  // The initial global plan (start ... goal), the planner's time for it and its certified gap;
  // whose path it is and why it flies, and the fewest turns of an optimal path
  // (planner::Plan::flown, flown_why, optimum_turns).
  void set_plan(std::vector<Cell> cells, double runtime_ms, std::optional<double> gap_pct = std::nullopt,
                std::string flown = {}, std::string flown_why = {}, std::optional<int> optimum_turns = std::nullopt);
  const std::vector<Cell>& key_nodes() const { return r_.key_nodes; }
  // The key nodes as cell centres, the path the executive flies.
  std::vector<Vec2> key_node_points() const;
  // At rest on the start cell's centre, facing key node 1 (needs set_plan).
  VehicleState take_off_state() const;
  // The time limit: max_time_s when > 0, else 4x the planned path at v_max plus the
  // replanning budget plus 2 minutes (docs/flight.md#termination); and it in ticks.
  double time_limit_s(double max_time_s) const;
  long max_ticks(double max_time_s) const;

  // The take-off sample (t = 0); reserves room for `ticks` periods.
  void start(const VehicleState& initial, long ticks);

  // A pop-up appearing with the vehicle inside it, or closer to its edge than the vehicle can
  // stop in (v^2 / 2 decel plus one period at its speed), is an incursion: it joins the truth
  // (and counts in violations) only once the vehicle is out of it and could stop short of it.
  template <class F>
  void popups_due(double t, Vec2 vehicle_m, F&& on_appear) {
    schedule_.due(t, vehicle_m, [&](int i, const Popup& p) {
      if (appears_on_vehicle(vehicle_m, p)) {
        schedule_.event(static_cast<std::size_t>(i)).incursion = true;
        incursions_.push_back(i);
      } else {
        truth_.set_popup(i, p.center_m, p.radius_m);
      }
      on_appear(i, p);
    });
  }
  void cycle(double us) { cycle_us_.push_back(us); }
  void replan(ReplanEvent event) { r_.replan_events.push_back(std::move(event)); }
  bool decided(double t, executive::Mode mode, int subpath);
  bool flown(double t, Vec2 before, const VehicleState& after, const StepRecord& step);
  // Ends the flight for a reason of the loop's own (e.g. "executive not responding").
  void end(std::string reason) { r_.end_reason = std::move(reason); }

  const FlightResult& record() const { return r_; }
  const PopupSchedule& schedule() const { return schedule_; }
  double period_s() const { return dt_; }

  // Completes the record: times, sub-path times, flown cost, cycle statistics, counters.
  FlightResult finish(const FlightEnd& end);

 private:
  void close_subpaths(double t, int subpath);
  bool appears_on_vehicle(Vec2 vehicle_m, const Popup& p) const;
  // The incursions' time and depth for the period ending at `after`; ends those the vehicle left.
  void track_incursions(const VehicleState& after);

  const Scenario& scenario_;
  executive::ExecutiveConfig config_;
  double dt_;
  double hold_settle_s_;
  ThreatField truth_;
  PopupSchedule schedule_;
  FlightResult r_;
  std::vector<double> cycle_us_;
  std::vector<double> subpath_end_{0.0};
  int last_subpath_ = 0;
  double terminal_hold_since_ = -1.0;
  std::vector<int> incursions_;  // pop-ups whose incursion has not ended
};

}  // namespace hexnav::flight
