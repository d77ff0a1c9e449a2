#pragma once

#include <catch2/catch.hpp>
#include <cmath>

#include "hexnav/common/vehicle.hpp"
#include "hexnav/flight/flight.hpp"

namespace hexnav::test {

// Every recorded period of a flight keeps the vehicle limits it was flown with (r.limits) and
// follows the exact arc of its recorded rates.
inline void check_flight_limits(const flight::FlightResult& r, double period_s) {
  const VehicleLimits& l = r.limits;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const VehicleState& a = r.samples[i - 1].state;
    const VehicleState& b = r.samples[i].state;
    REQUIRE(r.samples[i].t_s - r.samples[i - 1].t_s == Approx(period_s));
    REQUIRE(b.v_mps >= l.v_min_mps - 1e-9);
    REQUIRE(b.v_mps <= l.v_max_mps + 1e-9);
    REQUIRE(std::abs(b.omega_radps) <= l.omega_max_radps + 1e-9);
    REQUIRE(b.v_mps - a.v_mps <= l.accel_mps2 * period_s + 1e-9);
    REQUIRE(a.v_mps - b.v_mps <= l.decel_mps2 * period_s + 1e-9);
    REQUIRE(std::abs(b.omega_radps - a.omega_radps) <= l.alpha_max_radps2 * period_s + 1e-9);
    const VehicleState e = integrate_arc(a, b.v_mps, b.omega_radps, period_s);
    REQUIRE(distance(e.position_m, b.position_m) < 1e-6);
  }
}

}  // namespace hexnav::test
