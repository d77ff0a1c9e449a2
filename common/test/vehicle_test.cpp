#include "hexnav/common/vehicle.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using hexnav::VehicleLimits;
using hexnav::VehicleModel;
using hexnav::VehicleState;
using hexnav::VelocityCommand;

namespace {
constexpr double kPi = std::numbers::pi;
}

TEST_CASE("wrap_angle maps every angle to -pi < a <= pi", "[vehicle]") {
  CHECK(hexnav::wrap_angle(kPi) == Approx(kPi));
  CHECK(hexnav::wrap_angle(-kPi) == Approx(kPi));
  CHECK(hexnav::wrap_angle(3 * kPi / 2) == Approx(-kPi / 2));
  CHECK(hexnav::wrap_angle(-5 * kPi / 2) == Approx(-kPi / 2));
  CHECK(hexnav::wrap_angle(0.25) == Approx(0.25));
}

TEST_CASE("integrate_arc follows the closed-form circle of a constant (v, omega)", "[vehicle]") {
  // v = 40 m/s, omega = 10 deg/s: radius 229.18 m, centre to the left of the start pose.
  const double v = 40.0;
  const double w = hexnav::deg_to_rad(10.0);
  const double r = v / w;
  VehicleState s;
  s.position_m = {100.0, -50.0};
  s.heading_rad = hexnav::deg_to_rad(30.0);
  const hexnav::Vec2 c = s.position_m + hexnav::Vec2{-std::sin(s.heading_rad), std::cos(s.heading_rad)} * r;
  VehicleState x = s;
  for (int k = 1; k <= 500; ++k) {  // 50 s = 500 deg of arc, more than a full turn
    x = hexnav::integrate_arc(x, v, w, 0.1);
    const double th = s.heading_rad + w * 0.1 * k;
    const hexnav::Vec2 expect = c + hexnav::Vec2{std::sin(th), -std::cos(th)} * r;
    REQUIRE(x.position_m.x == Approx(expect.x).margin(1e-6));
    REQUIRE(x.position_m.y == Approx(expect.y).margin(1e-6));
    REQUIRE(std::abs(hexnav::wrap_angle(x.heading_rad - th)) < 1e-9);
  }
  CHECK(x.v_mps == v);
  CHECK(x.omega_radps == w);
}

TEST_CASE("integrate_arc flies straight lines and matches Euler as omega goes to zero", "[vehicle]") {
  VehicleState s;
  s.heading_rad = hexnav::deg_to_rad(-45.0);
  const VehicleState a = hexnav::integrate_arc(s, 50.0, 0.0, 2.0);
  CHECK(a.position_m.x == Approx(100.0 / std::sqrt(2.0)));
  CHECK(a.position_m.y == Approx(-100.0 / std::sqrt(2.0)));
  // Just above and below the straight-line branch threshold the two formulas agree.
  const VehicleState b = hexnav::integrate_arc(s, 50.0, 1e-8, 0.1);
  const VehicleState c = hexnav::integrate_arc(s, 50.0, 1e-7, 0.1);
  CHECK(b.position_m.x == Approx(c.position_m.x).margin(1e-9));
  CHECK(b.position_m.y == Approx(c.position_m.y).margin(1e-9));
}

TEST_CASE("VehicleModel keeps every limit and counts commands it had to change", "[vehicle]") {
  VehicleLimits lim;
  VehicleModel m(lim);
  // Full-speed, full-turn command from rest: the acceleration limits ramp it up.
  double prev_v = 0.0;
  double prev_w = 0.0;
  for (int k = 0; k < 100; ++k) {
    const VehicleState& s = m.step({100.0, 10.0}, 0.1);
    REQUIRE(s.v_mps <= lim.v_max_mps + 1e-12);
    REQUIRE(s.omega_radps <= lim.omega_max_radps + 1e-12);
    REQUIRE(s.v_mps - prev_v <= lim.accel_mps2 * 0.1 + 1e-12);
    REQUIRE(s.omega_radps - prev_w <= lim.alpha_max_radps2 * 0.1 + 1e-12);
    prev_v = s.v_mps;
    prev_w = s.omega_radps;
  }
  CHECK(m.state().v_mps == Approx(lim.v_max_mps));
  CHECK(m.state().omega_radps == Approx(lim.omega_max_radps));
  CHECK(m.clamped_commands() == 100);
  // A command inside the window passes unchanged and is not counted.
  m.step({49.5, lim.omega_max_radps - 0.01}, 0.1);
  CHECK(m.state().v_mps == Approx(49.5));
  CHECK(m.clamped_commands() == 100);
  // Braking is limited by decel, and v never goes below v_min.
  m.step({0.0, 0.0}, 0.1);
  CHECK(m.state().v_mps == Approx(49.5 - lim.decel_mps2 * 0.1));
  // NaN holds the current rates and is counted.
  const double v_before = m.state().v_mps;
  m.step({std::nan(""), 0.0}, 0.1);
  CHECK(m.state().v_mps == v_before);
  CHECK(m.clamped_commands() == 102);
}

TEST_CASE("VehicleLimits::validate names the bad field", "[vehicle]") {
  CHECK(VehicleLimits{}.validate().ok());
  VehicleLimits l;
  l.v_min_mps = 60.0;
  REQUIRE_FALSE(l.validate().ok());
  CHECK(error_text(l.validate()).find("v_min_mps") != std::string::npos);
  l = {};
  l.omega_max_radps = std::nan("");
  // Messages name the parameter's key (vehicle_limits_params()), in the unit a scenario writes.
  CHECK_THAT(error_text(l.validate()), Catch::StartsWith("omega_max_degps: must be a finite number > 0 deg/s, got nan"));
  l = {};
  l.decel_mps2 = 0.0;
  CHECK(error_text(l.validate()).find("decel_mps2") != std::string::npos);
}

TEST_CASE("dynamic_window: the limits within one period's accelerations, outside them, back at full rate", "[vehicle]") {
  const VehicleLimits lim;
  VehicleState s;
  s.v_mps = 40.0;
  s.omega_radps = 0.0;
  hexnav::DynamicWindow w = hexnav::dynamic_window(lim, s, 0.1);
  CHECK(w.v_lo == Approx(39.0));
  CHECK(w.v_hi == Approx(41.0));
  CHECK(w.omega_lo == Approx(-hexnav::deg_to_rad(5.0)));
  CHECK(w.omega_hi == Approx(hexnav::deg_to_rad(5.0)));
  // At the limits the window is cut by them.
  s.v_mps = 49.5;
  s.omega_radps = lim.omega_max_radps;
  w = hexnav::dynamic_window(lim, s, 0.1);
  CHECK(w.v_hi == lim.v_max_mps);
  CHECK(w.omega_hi == lim.omega_max_radps);
  // Overspeed and over-rate (a bad initial state): one value, full deceleration, no jump.
  s.v_mps = 80.0;
  s.omega_radps = -hexnav::deg_to_rad(40.0);
  w = hexnav::dynamic_window(lim, s, 0.1);
  CHECK(w.v_lo == Approx(79.0));
  CHECK(w.v_hi == Approx(79.0));
  CHECK(w.omega_lo == Approx(-hexnav::deg_to_rad(35.0)));
  CHECK(w.omega_hi == Approx(-hexnav::deg_to_rad(35.0)));
  // The vehicle model clamps into exactly this window.
  VehicleModel m(lim, s);
  m.step({50.0, 0.0}, 0.1);
  CHECK(m.state().v_mps == Approx(79.0));
  CHECK(m.state().omega_radps == Approx(-hexnav::deg_to_rad(35.0)));
  CHECK(m.clamped_commands() == 1);
}
