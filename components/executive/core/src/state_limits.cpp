#include "hexnav/executive/state_limits.hpp"

#include <cmath>
#include <numbers>

#include "hexnav/executive/executive.hpp"

namespace hexnav::executive {

StateLimits StateLimits::from(const VehicleLimits& limits, const Grid& grid) noexcept {
  StateLimits l;
  l.v_max_mps = limits.v_max_mps;
  l.omega_max_radps = limits.omega_max_radps;
  l.area_min_m = grid.min_corner_m();
  l.area_max_m = grid.max_corner_m();
  return l;
}

StateLimits StateLimits::from(const ExecutiveConfig& config, const Grid& grid) noexcept { return from(config.limits, grid); }

StateFault check_state(double x_m, double y_m, double heading_rad, double v_mps, double omega_radps,
                       const StateLimits& limits) noexcept {
  if (!std::isfinite(x_m)) return {"x_m", "not finite", x_m};
  if (!std::isfinite(y_m)) return {"y_m", "not finite", y_m};
  if (!std::isfinite(heading_rad)) return {"heading_rad", "not finite", heading_rad};
  if (!std::isfinite(v_mps)) return {"v_mps", "not finite", v_mps};
  if (!std::isfinite(omega_radps)) return {"omega_radps", "not finite", omega_radps};
  if (v_mps < 0.0 || v_mps > StateLimits::kSpeedFactor * limits.v_max_mps) return {"v_mps", "must be in [0, 2 v_max_mps]", v_mps};
  if (std::abs(omega_radps) > StateLimits::kTurnRateFactor * limits.omega_max_radps)
    return {"omega_radps", "must be within 2 omega_max in magnitude", omega_radps};
  if (std::abs(heading_rad) > std::numbers::pi + StateLimits::kHeadingSlack_rad)
    return {"heading_rad", "must be in [-pi, pi]", heading_rad};
  const double margin = StateLimits::kOutsideMargin_m;
  if (x_m < limits.area_min_m.x - margin || x_m > limits.area_max_m.x + margin) return {"x_m", "more than 10 km outside the map", x_m};
  if (y_m < limits.area_min_m.y - margin || y_m > limits.area_max_m.y + margin) return {"y_m", "more than 10 km outside the map", y_m};
  return {};
}

}  // namespace hexnav::executive
