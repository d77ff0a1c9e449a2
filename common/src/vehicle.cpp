#include "hexnav/common/vehicle.hpp"

#include "hexnav/common/param_table.hpp"

#include <algorithm>
#include <cmath>

namespace hexnav {

double wrap_angle(double rad) {
  constexpr double kPi = std::numbers::pi;
  double a = std::remainder(rad, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

const params::Table<VehicleLimits>& vehicle_limits_params() {
  using params::Range;
  static const params::Table<VehicleLimits> table = [] {
    params::Table<VehicleLimits> t("vehicle");
    t.add("v_min_mps", "m/s", &VehicleLimits::v_min_mps, Range::at_least(0), "ours (paper: none)", "lowest speed (<= v_max)");
    t.add("v_max_mps", "m/s", &VehicleLimits::v_max_mps, Range::above(0), "paper 6.3", "highest speed");
    t.add("omega_max_degps", "deg/s", &VehicleLimits::omega_max_radps, Range::above(0), "paper 6.3", "highest |turn rate|",
          deg_to_rad, rad_to_deg);
    t.add("accel_mps2", "m/s^2", &VehicleLimits::accel_mps2, Range::above(0), "paper 6.3", "linear acceleration");
    t.add("decel_mps2", "m/s^2", &VehicleLimits::decel_mps2, Range::above(0),
          "ours: the paper gives one acceleration; used for braking too",
          "linear deceleration: eq. 13's lower bound, eq. 14, holds");
    t.add("alpha_max_degps2", "deg/s^2", &VehicleLimits::alpha_max_radps2, Range::above(0),
          "paper 6.3 (angular acceleration), both directions", "highest |d omega/dt|", deg_to_rad, rad_to_deg);
    t.rule([](const VehicleLimits& l) -> Result<void> {
      if (l.v_min_mps > l.v_max_mps) return Error{"v_min_mps", "must not exceed v_max_mps"};
      return {};
    });
    return t;
  }();
  return table;
}

Result<void> VehicleLimits::validate() const { return vehicle_limits_params().validate(*this); }

namespace {

// [lo, hi] = [limit_lo, limit_hi] intersected with [now - down, now + up]; when they do not
// meet, the reachable end nearest the limits.
void window_1d(double now, double down, double up, double limit_lo, double limit_hi, double& lo, double& hi) {
  lo = std::max(limit_lo, now - down);
  hi = std::min(limit_hi, now + up);
  if (lo > hi) {
    if (now > limit_hi) hi = lo; else lo = hi;
  }
}

}  // namespace

DynamicWindow dynamic_window(const VehicleLimits& l, const VehicleState& s, double dt_s) {
  DynamicWindow w;
  window_1d(s.v_mps, l.decel_mps2 * dt_s, l.accel_mps2 * dt_s, l.v_min_mps, l.v_max_mps, w.v_lo, w.v_hi);
  window_1d(s.omega_radps, l.alpha_max_radps2 * dt_s, l.alpha_max_radps2 * dt_s, -l.omega_max_radps, l.omega_max_radps,
            w.omega_lo, w.omega_hi);
  return w;
}

VehicleState integrate_arc(const VehicleState& s, double v_mps, double omega_radps, double dt_s) {
  VehicleState n = s;
  const double dtheta = omega_radps * dt_s;
  if (std::abs(dtheta) < 1e-9) {
    // Straight (or nearly): the arc formula divides by omega. Second-order term keeps the
    // two branches continuous.
    const double mid = s.heading_rad + 0.5 * dtheta;
    n.position_m = s.position_m + Vec2{std::cos(mid), std::sin(mid)} * (v_mps * dt_s);
  } else {
    const double r = v_mps / omega_radps;
    const double h1 = s.heading_rad + dtheta;
    n.position_m = s.position_m + Vec2{std::sin(h1) - std::sin(s.heading_rad), std::cos(s.heading_rad) - std::cos(h1)} * r;
  }
  n.heading_rad = wrap_angle(s.heading_rad + dtheta);
  n.v_mps = v_mps;
  n.omega_radps = omega_radps;
  return n;
}

VehicleModel::VehicleModel(const VehicleLimits& limits, const VehicleState& initial) : limits_(limits), state_(initial) {}

const VehicleState& VehicleModel::step(const VelocityCommand& cmd, double dt_s) {
  double v = cmd.v_mps;
  double w = cmd.omega_radps;
  bool clamped = false;
  if (!std::isfinite(v) || !std::isfinite(w)) {
    v = state_.v_mps;
    w = state_.omega_radps;
    clamped = true;
  }
  const DynamicWindow win = dynamic_window(limits_, state_, dt_s);
  const double v_new = std::clamp(v, win.v_lo, win.v_hi);
  const double w_new = std::clamp(w, win.omega_lo, win.omega_hi);
  if (std::abs(v_new - v) > 1e-9 || std::abs(w_new - w) > 1e-9) clamped = true;
  if (clamped) ++clamped_;
  state_ = integrate_arc(state_, v_new, w_new, dt_s);
  return state_;
}

}  // namespace hexnav
