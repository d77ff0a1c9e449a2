#include "hexnav/flight/loop.hpp"

#include <algorithm>
#include <cmath>

namespace hexnav::flight {

VelocityCommand failsafe_rates(const VehicleModel& model, double dt) {
  const DynamicWindow w = dynamic_window(model.limits(), model.state(), dt);
  return {w.v_lo, std::clamp(0.0, w.omega_lo, w.omega_hi)};
}

LoopVehicle::LoopVehicle(const Scenario& mission, std::optional<std::size_t> fleet_index, const executive::ExecutiveConfig& config,
                         double popup_guard_m, double hold_settle_s, VehicleModel& m)
    : scenario(fleet_index ? vehicle_scenario(mission, *fleet_index) : mission),
      rec(scenario, config, popup_guard_m, hold_settle_s),
      model(m) {
  if (fleet_index) {
    const FleetVehicle& fv = mission.vehicles[*fleet_index];
    id = fv.id;
    launch_s = fv.launch_s;
  } else {
    id = 1;
  }
}

void LoopVehicle::take(const Command& c) {
  cmd = c;
  failsafe = false;
  ++commands;
  fallbacks += c.fallback ? 1 : 0;
  const bool now = c.reason == executive::Reason::give_way;
  give_ways += now && !giving_way_ ? 1 : 0;
  giving_way_ = now;
  rec.cycle(c.cycle_us);
}

double closest_approach(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, double* u_out) {
  // The relative position r(u) = (a0 - b0) + u ((a1 - a0) - (b1 - b0)), u in [0, 1].
  const Vec2 r0 = a0 - b0;
  const Vec2 dr = (a1 - a0) - (b1 - b0);
  const double dd = dr.dot(dr);
  const double u = dd > 1e-18 ? std::clamp(-r0.dot(dr) / dd, 0.0, 1.0) : 0.0;
  if (u_out != nullptr) *u_out = u;
  return (r0 + dr * u).norm();
}

FlightLoop::FlightLoop(double separation_m, Log log) : separation_m_(separation_m), log_(std::move(log)) {}

LoopVehicle& FlightLoop::add(std::unique_ptr<LoopVehicle> v) {
  v->index = vehicles_.size();
  vehicles_.push_back(std::move(v));
  return *vehicles_.back();
}

std::vector<VehicleState> FlightLoop::launch(double max_time_s) {
  std::vector<VehicleState> init;
  end_tick_ = 0;
  if (!vehicles_.empty()) dt_ = vehicles_.front()->rec.period_s();
  for (auto& v : vehicles_) {
    const VehicleState s = v->rec.take_off_state();
    v->model.reset(s);
    v->max_ticks = v->rec.max_ticks(max_time_s);
    v->launch_tick = static_cast<long>(std::ceil(v->launch_s / dt_ - 1e-9));
    v->rec.start(s, v->max_ticks);
    end_tick_ = std::max(end_tick_, v->launch_tick + v->max_ticks);
    init.push_back(s);
  }
  const std::size_t n = vehicles_.size();
  pairs_.assign(n * n, {});
  met_.assign(n * n, false);
  return init;
}

void FlightLoop::land(LoopVehicle& v, double end_t) {
  v.airborne = false;
  mission_end_ = std::max(mission_end_, end_t);
}

void FlightLoop::run(CommandSource& source) {
  for (long k = 0; k < end_tick_; ++k) {
    if (source.stopped()) {
      interrupted_ = true;
      early_end_ = "interrupted";
      break;
    }
    const double t = static_cast<double>(k) * dt_;
    bool any = false;
    for (auto& v : vehicles_) {
      if (!v->launched && k >= v->launch_tick) v->launched = v->airborne = true;
      v->moved = false;
      any = any || v->airborne || !v->launched;
    }
    if (!any) break;
    source.publish(k, t);
    if (!source.commands(k, t)) {
      if (early_end_.empty() || source.stopped()) {
        interrupted_ = true;
        early_end_ = "interrupted";
      }
      break;
    }
    // Arrived or aborted: the flight ends on the tick the executive says so, before moving.
    for (auto& v : vehicles_) {
      if (!v->airborne) continue;
      v->end_mode = v->cmd.mode;
      if (!v->failsafe && v->rec.decided(v->tau(k), v->cmd.mode, v->cmd.subpath)) {
        land(*v, t);
        source.landed(*v);
      }
    }
    for (auto& v : vehicles_) {
      if (v->airborne) fly(*v, k, t, source);
    }
    truth(t);
  }
}

void FlightLoop::fly(LoopVehicle& v, long k, double t, CommandSource& source) {
  const double tau = v.tau(k);
  const double dt = dt_;
  source.flying(v, t);
  v.before = v.model.state().position_m;
  StepRecord step{v.cmd.subpath, v.cmd.mode, v.cmd.reason, v.cmd.fallback, v.cmd.cycle_us};
  if (!v.failsafe) {
    v.braking = false;
    v.model.step(v.cmd.rates, dt);
  } else {
    // The autopilot's own hold: full braking within the limits, recorded as holding.
    if (!v.braking) {
      v.braking = true;
      v.held = false;
      v.failsafe_since_s = tau;
      if (log_) {
        log_((vehicles_.size() > 1 ? "vehicle " + std::to_string(v.id) + ", " : std::string()) + "t " + std::to_string(tau) +
             " s: no command within the deadline: the vehicle brakes to a hold");
      }
    }
    v.model.step(failsafe_rates(v.model, dt), dt);
    if (!v.held && v.model.state().v_mps <= v.model.limits().v_min_mps + 1e-6) {
      v.held = true;
      brake_s_.push_back(tau + dt - v.failsafe_since_s);
    }
    step = {v.cmd.subpath, executive::Mode::holding, executive::Reason::none, false, 0.0};
  }
  v.moved = true;
  if (v.rec.flown(tau, v.before, v.model.state(), step) || v.local(k) + 1 >= v.max_ticks) {
    land(v, t + dt);
    source.landed(v);
  }
}

void FlightLoop::truth(double t) {
  flown_until_ = std::max(flown_until_, t + dt_);
  // Every pair that flew this period, at the closest approach of their segments.
  const std::size_t n = vehicles_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const LoopVehicle& a = *vehicles_[i];
    if (!a.moved) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      const LoopVehicle& b = *vehicles_[j];
      if (!b.moved) continue;
      const Vec2 a0 = a.before, a1 = a.model.state().position_m;
      const Vec2 b0 = b.before, b1 = b.model.state().position_m;
      double u = 0.0;
      const double d = closest_approach(a0, a1, b0, b1, &u);
      min_separation_m_ = std::min(min_separation_m_, d);
      if (d < separation_m_) ++separation_violations_;
      ClosestApproach& c = pairs_[i * n + j];
      met_[i * n + j] = true;
      if (d < c.distance_m) c = {a.id, b.id, t + u * dt_, d, a0 + (a1 - a0) * u, b0 + (b1 - b0) * u};
    }
  }
}

void FlightLoop::close() {
  if (early_end_.empty()) return;
  for (auto& v : vehicles_) {
    if (v->airborne) v->rec.end(early_end_);
  }
}

std::vector<ClosestApproach> FlightLoop::closest() const {
  std::vector<ClosestApproach> out;
  for (std::size_t i = 0; i < pairs_.size(); ++i) {
    if (met_[i]) out.push_back(pairs_[i]);
  }
  std::sort(out.begin(), out.end(), [](const ClosestApproach& x, const ClosestApproach& y) { return x.distance_m < y.distance_m; });
  return out;
}

}  // namespace hexnav::flight
