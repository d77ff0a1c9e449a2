#pragma once

#include <catch2/catch.hpp>
#include <cmath>

#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/flight/flight.hpp"

namespace hexnav::test {

// The flight options a scenario asks for: the executive configured from its uav: overrides.
inline flight::FlightOptions options_for(const Scenario& s) {
  flight::FlightOptions o;
  const auto c = executive::ExecutiveConfig::from_overrides(s.uav, s.source);
  REQUIRE(c.ok());
  o.exec = *c;
  return o;
}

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

// How a flight ended, checked against the scenario rather than taken from its own flags: it
// takes off from the start cell on a global path from start to goal, and either arrived (its
// last recorded position within the executive's acceptance radius of the goal, plus the one
// period flown after the arriving tick; that tick itself ends the flight unrecorded) or ended in
// a terminal hold that says why (no path, or the replan limit), the executive holding for that
// reason in the last recorded period.
inline void check_flight_end(const flight::FlightResult& r, const Scenario& s, const executive::ExecutiveConfig& c) {
  using executive::Mode;
  using executive::Reason;
  const Grid& g = s.map.grid();
  REQUIRE(r.samples.size() >= 2);
  CHECK(distance(r.samples.front().state.position_m, g.center(s.start)) < 1e-6);
  CHECK(r.samples.front().t_s == 0.0);
  CHECK(r.total_time_s == Approx(r.samples.back().t_s));
  REQUIRE_FALSE(r.global_path.empty());
  CHECK(r.global_path.front() == s.start);
  CHECK(r.global_path.back() == s.goal);
  const flight::Sample& last = r.samples.back();
  if (r.reached) {
    CHECK(r.end_mode == Mode::arrived);
    CHECK(r.end_reason == "arrived");
    CHECK(distance(last.state.position_m, g.center(s.goal)) <=
          c.acceptance_radius_m + c.limits.v_max_mps * c.idwa.control_period_s + 1e-6);
  } else {
    CHECK(r.end_mode == Mode::holding);
    CHECK(last.mode == Mode::holding);
    const bool no_path = r.end_reason.rfind("holding: no_path", 0) == 0;
    const bool limit = r.end_reason.rfind("holding: replan_limit", 0) == 0;
    CHECK((no_path || limit));
    CHECK(last.reason == (no_path ? Reason::no_path : Reason::replan_limit));
  }
}

}  // namespace hexnav::test
