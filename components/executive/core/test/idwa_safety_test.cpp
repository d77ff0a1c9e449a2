// IDWA's safety (idwa.cpp): swept clearance, nothing admissible, inside the safety radius, inside
// an obstacle or a pop-up: every rollout it admits and how it leaves.
#include "idwa_test_support.hpp"

#include "hexnav/executive/idwa.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "hexnav/common/param_table.hpp"
#include "hexnav/common/rng.hpp"
#include "hexnav/common/vehicle.hpp"
#include "test_maps.hpp"

using namespace hexnav;
using namespace hexnav::executive;
using namespace hexnav::executive::idwa_test;

TEST_CASE("Swept clearance is a lower bound within a step of the per-point clearance", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  IdwaConfig swept;
  IdwaConfig point = swept;
  point.clearance_mode = ClearanceMode::per_point;
  Idwa a(swept, VehicleLimits{});
  Idwa b(point, VehicleLimits{});
  const Vec2 obstacle = map.grid().center({5, 6});
  Rng rng(5);
  int compared = 0;
  for (int i = 0; i < 100; ++i) {
    const double bearing = rng.uniform(-kPi, kPi);
    const Vec2 p = obstacle + Vec2{std::cos(bearing), std::sin(bearing)} * rng.uniform(700, 1000);
    const VehicleState s = cruising(p, wrap_angle(bearing + kPi + rng.uniform(-0.8, 0.8)), rng.uniform(10, 50));
    a.step(s, obstacle, field);
    b.step(s, obstacle, field);
    REQUIRE(a.candidates().size() == b.candidates().size());
    for (std::size_t k = 0; k < a.candidates().size(); ++k) {
      const Candidate& ca = a.candidates()[k];
      const Candidate& cb = b.candidates()[k];
      if (ca.rejection == Rejection::safety_radius || cb.rejection == Rejection::safety_radius) continue;
      REQUIRE(ca.clearance_m <= cb.clearance_m + 1e-6);
      REQUIRE(ca.clearance_m >= cb.clearance_m - 10.0);  // <= one 5 m step plus the sagitta
      ++compared;
    }
  }
  CHECK(compared > 1000);
  // And the swept mode asks FCL far less.
  CHECK(a.counters().queries * 5 < b.counters().queries);
}

TEST_CASE("With nothing admissible IDWA brakes hard and turns away from the nearest threat", "[idwa]") {
  // A pocket: free cell (2, 2) closed on every side but one; the vehicle flies fast at the
  // obstacle just ahead.
  const Map map = test::map_from_picture({
      ".......",
      ".......",
      ".......",
      "...#...",
      ".......",
      ".......",
  });
  ThreatField field(map);
  const IdwaConfig cfg;
  const VehicleLimits lim;
  Idwa idwa(cfg, lim);
  const Vec2 c = map.grid().center({2, 3});
  // 120 m from the flat west face, at full speed, heading at it a little to the south of east:
  // every rollout breaches the 100 m safety radius.
  const VehicleState s = cruising(c + Vec2{-620, 40}, -0.1, 50.0);
  const IdwaDecision& d = idwa.step(s, c + Vec2{1500, 0}, field);
  REQUIRE(d.fallback);
  CHECK(d.stats.admissible == 0);
  CHECK(d.stats.rejected_safety == d.stats.candidates);
  CHECK(d.command.v_mps == Approx(idwa.window(s).v_lo));
  // The nearest point (due east) lies left of a heading a little south of east: turn right.
  CHECK(d.command.omega_radps == Approx(idwa.window(s).omega_lo));
  CHECK(idwa.counters().fallbacks == 1);
}

TEST_CASE("Inside the safety radius IDWA admits only rollouts that get no closer", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  field.set_popup(0, {5000, 5000}, 800.0);
  Idwa idwa(IdwaConfig{}, VehicleLimits{});
  // 50 m from the pop-up's edge, heading away from it.
  const VehicleState s = cruising({5000 + 850, 5000}, 0.0, 20.0);
  const IdwaDecision& d = idwa.step(s, {9000, 5000}, field);
  CHECK_FALSE(d.fallback);
  CHECK(d.command.v_mps > 0.0);
}

TEST_CASE("At rest just inside the safety radius, facing the pop-up, IDWA turns in place and leaves", "[idwa]") {
  // Campaign seeds 3 and 37 (docs/experiments.md#pop-up-campaign): the vehicle braked to a stop
  // 99.97 m from a pop-up, heading at it. Every rollout that moves ends closer, and one that does
  // not move did not end farther out, so all were rejected; the fallback's turn flipped as the
  // heading crossed the bearing, and the vehicle stood there until its replans ran out.
  const Map map = open_map();
  ThreatField field(map);
  const Vec2 c{3000, 3000};
  const double r = 800.0;
  field.set_popup(0, c, r);
  const VehicleLimits limits;
  Idwa idwa(IdwaConfig{}, limits);
  const double band = r + idwa.config().safety_radius_m;
  // Bearing 30 deg from the pop-up's centre, heading back at it (a few degrees off), at rest.
  const Vec2 dir{std::cos(kPi / 6), std::sin(kPi / 6)};
  VehicleModel vehicle(limits, cruising(c + dir * (band - 0.03), kPi / 6 + kPi + 0.1, 0.0));
  const Vec2 goal = c + Vec2{-dir.y, dir.x} * 3000.0 + dir * 1500.0;  // beside the pop-up, out of the band
  const IdwaDecision& first = idwa.step(vehicle.state(), goal, field);
  CHECK_FALSE(first.fallback);
  CHECK(first.command.v_mps == 0.0);
  CHECK(first.command.omega_radps != 0.0);
  const double dt = idwa.config().control_period_s;
  double closest = distance(vehicle.state().position_m, c);
  // It turns on the spot, then flies off: out of the band within a bounded number of ticks.
  int ticks = 0;
  while (distance(vehicle.state().position_m, c) < band + 50.0 && ticks < 600) {
    const IdwaDecision& d = idwa.step(vehicle.state(), goal, field);
    vehicle.step(d.command, dt);
    closest = std::min(closest, distance(vehicle.state().position_m, c));
    ++ticks;
  }
  INFO("ticks " << ticks << ", closest " << closest - r << " m from the disk");
  CHECK(distance(vehicle.state().position_m, c) >= band + 50.0);
  // Leaving, the recovery rule lets a rollout dip 1 m below the cycle's clearance (its
  // tolerance): a few metres in all (3.9 m when written), never toward the disk itself.
  CHECK(closest >= band - 5.0);
}

TEST_CASE("Inside an obstacle every turning rollout is rejected and the swept query asks no negative range", "[idwa]") {
  // Deep inside an obstacle cell: every chunk of every rollout is in contact, so the swept
  // minimum is -sag of a 10-step chunk, and the last chunk (9 steps, a smaller sagitta) would
  // ask the field with clearance + sag < 0, which ThreatField asserts against (it did, from
  // this state inside a pop-up, before swept_clearance skipped chunks that cannot lower the
  // minimum; inside a pop-up IDWA now escapes instead, next case).
  const Map map = open_map();
  ThreatField field(map);
  const Vec2 inside = map.grid().center({5, 6});
  const IdwaConfig cfg;
  REQUIRE(cfg.clearance_mode == ClearanceMode::swept);
  REQUIRE((cfg.predict_steps - 1) % cfg.sweep_steps != 0);  // chunks start at step 1: a shorter last one
  Idwa idwa(cfg, VehicleLimits{});
  for (const double w : {-0.1, -0.03, 0.03, 0.1}) {
    const VehicleState s = cruising(inside, 0.3, 20.0, w);
    const IdwaDecision& d = idwa.step(s, {9000, 5000}, field);
    REQUIRE(d.nearest.contact);
    CHECK_FALSE(d.escaping);
    CHECK(d.fallback);
    CHECK(d.stats.admissible == 0);
    CHECK(d.stats.rejected_safety == d.stats.candidates);
    CHECK(d.command.v_mps == Approx(idwa.window(s).v_lo));
  }
}

TEST_CASE("Inside a pop-up IDWA escapes: the rollout that ends farthest out of the disk, at any speed", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  const Vec2 c{3000, 3000};
  field.set_popup(0, c, 800.0);
  Idwa idwa(IdwaConfig{}, VehicleLimits{});
  // 300 m from the centre, heading away from it; the local goal lies across the disk, and the
  // hold's speed cap asks to stop: neither holds the vehicle inside.
  const VehicleState s = cruising(c + Vec2{300, 0}, 0.0, 30.0);
  const IdwaDecision& d = idwa.step(s, c - Vec2{3000, 0}, field, 0.0);
  REQUIRE(d.nearest.contact);
  CHECK(d.escaping);
  CHECK_FALSE(d.fallback);
  CHECK(d.command.v_mps == Approx(idwa.window(s).v_hi));
  CHECK(std::abs(d.command.omega_radps) < 1e-9);  // straight out, radially
  for (const Candidate& k : idwa.candidates()) {
    if (k.rejection == Rejection::none) CHECK(k.score <= idwa.candidates()[static_cast<std::size_t>(d.best)].score);
  }
  CHECK(idwa.counters().escapes == 1);
}

TEST_CASE("A vehicle inside a pop-up, heading for its centre, turns and leaves, then stays out", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  const Vec2 c{3000, 3000};
  const double r = 800.0;
  field.set_popup(0, c, r);
  const VehicleLimits limits;
  Idwa idwa(IdwaConfig{}, limits);
  VehicleModel vehicle(limits, cruising(c + Vec2{0, 400}, -kPi / 2, 40.0));
  const double dt = idwa.config().control_period_s;
  double deepest = 0.0;
  int ticks_inside = 0;
  // The slowest way out: brake, turn round, cross back. Bounded by ticks, not time.
  while (distance(vehicle.state().position_m, c) < r && ticks_inside < 2000) {
    const IdwaDecision& d = idwa.step(vehicle.state(), {9000, 9000}, field);
    CHECK(d.escaping);
    vehicle.step(d.command, dt);
    deepest = std::max(deepest, r - distance(vehicle.state().position_m, c));
    ++ticks_inside;
  }
  INFO("ticks inside " << ticks_inside << ", deepest " << deepest << " m");
  REQUIRE(distance(vehicle.state().position_m, c) >= r);
  // It went no deeper than its momentum carried it (40 m/s, turning at the limit): well short of the centre.
  CHECK(deepest < r - 100.0);
  for (int k = 0; k < 600; ++k) {
    const IdwaDecision& d = idwa.step(vehicle.state(), {9000, 9000}, field);
    vehicle.step(d.command, dt);
    CHECK(distance(vehicle.state().position_m, c) >= r);
  }
}
