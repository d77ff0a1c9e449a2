#include "hexnav/common/vehicle.hpp"

#include <algorithm>
#include <cmath>

namespace hexnav {

double wrap_angle(double rad) {
  constexpr double kPi = std::numbers::pi;
  double a = std::remainder(rad, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

std::optional<std::string> VehicleLimits::validate() const {
  const auto bad = [](const char* field, const char* rule) { return std::string(field) + ": " + rule; };
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(v_min_mps) || v_min_mps < 0.0) return bad("v_min_mps", "must be a finite number >= 0");
  if (!finite(v_max_mps) || v_max_mps <= 0.0) return bad("v_max_mps", "must be a finite number > 0");
  if (v_min_mps > v_max_mps) return bad("v_min_mps", "must not exceed v_max_mps");
  if (!finite(omega_max_radps) || omega_max_radps <= 0.0) return bad("omega_max_radps", "must be a finite number > 0");
  if (!finite(accel_mps2) || accel_mps2 <= 0.0) return bad("accel_mps2", "must be a finite number > 0");
  if (!finite(decel_mps2) || decel_mps2 <= 0.0) return bad("decel_mps2", "must be a finite number > 0");
  if (!finite(alpha_max_radps2) || alpha_max_radps2 <= 0.0) return bad("alpha_max_radps2", "must be a finite number > 0");
  return std::nullopt;
}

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
