#pragma once

// The one rule for a plausible vehicle state (docs/executive.md#vehicle-state-limits), used by
// the DDS adapter on every VehicleState sample and by the executive core on every state it is
// given: whatever one accepts, the other does too, so a state is never silently refused (the
// adapter counts what it rejects in ExecutiveStatus.rejected_states, the core in
// ExecutiveCounters::invalid_states). Plain types only; no allocation, no throwing.

#include <limits>

#include "hexnav/common/grid.hpp"
#include "hexnav/common/vec2.hpp"
#include "hexnav/common/vehicle.hpp"

namespace hexnav::executive {

struct ExecutiveConfig;

// The bounds a vehicle state must lie in. Default-constructed: the default vehicle limits and no
// map yet (any position).
struct StateLimits {
  // v in [0, kSpeedFactor v_max]: the vehicle flies forward; an estimate may overshoot v_max
  // (gusts, a dive), but twice it is a broken estimate.
  static constexpr double kSpeedFactor = 2.0;
  // |omega| <= kTurnRateFactor omega_max, for the same reason.
  static constexpr double kTurnRateFactor = 2.0;
  // |heading| <= pi + this: headings are wrapped (the wire's [-pi, pi]), less rounding.
  static constexpr double kHeadingSlack_rad = 1e-6;
  // A position farther than this outside the map's bounding box is a broken estimate (nearer,
  // it is a violation the executive must fly out of). Fixed, not the map's size: how far a bad
  // fix lands does not depend on how big the flight area is.
  static constexpr double kOutsideMargin_m = 10'000.0;

  double v_max_mps = VehicleLimits{}.v_max_mps;
  double omega_max_radps = VehicleLimits{}.omega_max_radps;
  Vec2 area_min_m{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  Vec2 area_max_m{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};

  static StateLimits from(const VehicleLimits& limits, const Grid& grid) noexcept;
  static StateLimits from(const ExecutiveConfig& config, const Grid& grid) noexcept;
};

// What is wrong with a state: the field (the wire's name: x_m, y_m, heading_rad, v_mps,
// omega_radps), a static rule text and the offending value. No field: nothing is wrong.
struct StateFault {
  const char* field = nullptr;
  const char* what = nullptr;
  double value = 0.0;

  explicit operator bool() const { return field != nullptr; }
};

// Checked in this order: x, y, heading, v, omega finite; v in [0, 2 v_max]; |omega| <= 2
// omega_max; |heading| <= pi + 1e-6; x, then y, within 10 km of the map's bounding box. Every
// bound is inclusive.
StateFault check_state(double x_m, double y_m, double heading_rad, double v_mps, double omega_radps,
                       const StateLimits& limits) noexcept;
inline StateFault check_state(const VehicleState& s, const StateLimits& limits) noexcept {
  return check_state(s.position_m.x, s.position_m.y, s.heading_rad, s.v_mps, s.omega_radps, limits);
}

}  // namespace hexnav::executive
