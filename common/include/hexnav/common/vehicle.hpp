#pragma once

#include <numbers>
#include <optional>
#include <string>

#include "hexnav/common/result.hpp"
#include "hexnav/common/vec2.hpp"

namespace hexnav {

namespace params {
template <typename C>
class Table;
}  // namespace params

inline constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }
// An angle wrapped to (-pi, pi].
double wrap_angle(double rad);

// Kinematic limits of the UAV (docs/model.md, paper section 6.3). The paper gives no minimum speed;
// 0 lets the vehicle hold position (a multirotor); a fixed-wing sets v_min_mps > 0.
struct VehicleLimits {
  double v_min_mps = 0.0;
  double v_max_mps = 50.0;
  double omega_max_radps = deg_to_rad(20.0);   // |omega| <= this
  double accel_mps2 = 10.0;                    // max linear acceleration
  double decel_mps2 = 10.0;                    // max linear deceleration
  double alpha_max_radps2 = deg_to_rad(50.0);  // max |d omega / dt|
  // Ok when usable, else an Error at the key and what is wrong (vehicle_limits_params() holds the rules).
  Result<void> validate() const;
};

// The vehicle limits' parameter table (param_table.hpp): keys in the scenario's units
// (omega_max_degps, alpha_max_degps2), ranges, sources. The executive's table includes it.
const params::Table<VehicleLimits>& vehicle_limits_params();

// Pose and rates of the unicycle (eq. 1-2): map frame, heading from +x counter-clockwise.
struct VehicleState {
  Vec2 position_m;
  double heading_rad = 0.0;
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

// What the executive commands: forward speed and turn rate, held for one control period.
struct VelocityCommand {
  double v_mps = 0.0;
  double omega_radps = 0.0;
};

// The rates one period of dt seconds can reach from s within the limits: eq. 12 (the limits)
// intersected with eq. 13 (accelerations over dt). The vehicle model clamps commands into it and
// IDWA samples it, so the two never disagree. A state outside the limits (a bad estimate, an
// initial overspeed) gets the one value closest to the limits that dt can reach: it is brought
// back at the full deceleration or angular acceleration, never in a jump.
struct DynamicWindow {
  double v_lo = 0.0, v_hi = 0.0;
  double omega_lo = 0.0, omega_hi = 0.0;
};
DynamicWindow dynamic_window(const VehicleLimits& limits, const VehicleState& s, double dt_s);

// Advances a pose by dt seconds at constant (v, omega): the exact arc of the unicycle, which
// the Euler form of eq. 2 approximates (docs/executive.md#vehicle). IDWA's rollouts use this very
// function (or its incremental form), so prediction and vehicle agree to rounding.
VehicleState integrate_arc(const VehicleState& s, double v_mps, double omega_radps, double dt_s);

// The vehicle model: each period it clamps the commanded (v, omega) into dynamic_window(), then
// flies that exact arc for dt. Rates are piecewise constant, the way IDWA predicts them.
class VehicleModel {
 public:
  explicit VehicleModel(const VehicleLimits& limits, const VehicleState& initial = {});
  const VehicleLimits& limits() const { return limits_; }
  const VehicleState& state() const { return state_; }
  void reset(const VehicleState& s) { state_ = s; clamped_ = 0; }
  // Applies the command for dt seconds; returns the new state. Non-finite commands are
  // treated as "hold the current rates" and counted as clamped.
  const VehicleState& step(const VelocityCommand& cmd, double dt_s);
  // Commands the limits changed (more than 1e-9): an executive that respects its dynamic
  // window never causes one.
  long clamped_commands() const { return clamped_; }

 private:
  VehicleLimits limits_;
  VehicleState state_;
  long clamped_ = 0;
};

}  // namespace hexnav
