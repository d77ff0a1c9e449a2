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

namespace {

constexpr double kPi = std::numbers::pi;

// 10 x 10, one obstacle cell at (5, 6).
Map open_map() {
  Map m(Grid(Layout::hex, 10, 10, 1000.0));
  m.set_obstacle({5, 6});
  return m;
}

VehicleState cruising(Vec2 p, double heading, double v = 40.0, double w = 0.0) {
  VehicleState s;
  s.position_m = p;
  s.heading_rad = heading;
  s.v_mps = v;
  s.omega_radps = w;
  return s;
}

}  // namespace

TEST_CASE("The paper preset carries the paper's IDWA values", "[idwa]") {
  const IdwaConfig c = IdwaConfig::paper();
  CHECK(c.heading_weight == 0.3);
  CHECK(c.clearance_weight == 0.2);
  CHECK(c.speed_weight == 0.5);
  CHECK(c.predict_dt_s == 0.1);
  CHECK(c.predict_steps == 50);
  CHECK(c.speed_resolution_mps == 0.5);
  const VehicleLimits l;
  CHECK(l.v_max_mps == 50.0);
  CHECK(l.omega_max_radps == Approx(deg_to_rad(20.0)));
  CHECK(l.accel_mps2 == 10.0);
  CHECK(l.alpha_max_radps2 == Approx(deg_to_rad(50.0)));
  CHECK_FALSE(c.validate().has_value());
}

TEST_CASE("IdwaConfig::validate names the offending field", "[idwa]") {
  IdwaConfig c;
  c.clearance_cap_m = 50.0;  // below the safety radius
  REQUIRE(c.validate());
  CHECK(c.validate()->rfind("clearance_cap_m", 0) == 0);
  c = {};
  c.predict_steps = 0;
  CHECK(c.validate()->rfind("predict_steps", 0) == 0);
  c = {};
  c.heading_weight = std::nan("");
  CHECK(c.validate()->rfind("heading_weight", 0) == 0);
  c = {};
  c.sweep_steps = 60;
  CHECK(c.validate()->rfind("sweep_steps", 0) == 0);
}

TEST_CASE("The dynamic window and every sample stay inside the vehicle limits", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  const VehicleLimits lim;
  const IdwaConfig cfg;
  Idwa idwa(cfg, lim);
  Rng rng(7);
  for (int i = 0; i < 300; ++i) {
    const VehicleState s = cruising({rng.uniform(1000, 8000), rng.uniform(1000, 7000)}, rng.uniform(-kPi, kPi),
                                    rng.uniform(0, lim.v_max_mps), rng.uniform(-lim.omega_max_radps, lim.omega_max_radps));
    const Window w = idwa.window(s);
    REQUIRE(w.v_lo >= lim.v_min_mps);
    REQUIRE(w.v_hi <= lim.v_max_mps);
    REQUIRE(w.v_lo >= s.v_mps - lim.decel_mps2 * cfg.control_period_s - 1e-12);
    REQUIRE(w.v_hi <= s.v_mps + lim.accel_mps2 * cfg.control_period_s + 1e-12);
    REQUIRE(w.omega_lo >= -lim.omega_max_radps);
    REQUIRE(w.omega_hi <= lim.omega_max_radps);
    REQUIRE(w.omega_lo >= s.omega_radps - lim.alpha_max_radps2 * cfg.control_period_s - 1e-12);
    REQUIRE(w.omega_hi <= s.omega_radps + lim.alpha_max_radps2 * cfg.control_period_s + 1e-12);
    const IdwaDecision& d = idwa.step(s, {9000, 8000}, field);
    REQUIRE(d.stats.candidates == static_cast<int>(idwa.candidates().size()));
    REQUIRE(d.stats.candidates <= idwa.max_candidates());
    for (const Candidate& c : idwa.candidates()) {
      REQUIRE(c.v_mps >= w.v_lo - 1e-12);
      REQUIRE(c.v_mps <= w.v_hi + 1e-12);
      REQUIRE(c.omega_radps >= w.omega_lo - 1e-12);
      REQUIRE(c.omega_radps <= w.omega_hi + 1e-12);
    }
    REQUIRE(d.command.v_mps >= w.v_lo - 1e-12);
    REQUIRE(d.command.v_mps <= w.v_hi + 1e-12);
    REQUIRE(d.command.omega_radps >= w.omega_lo - 1e-12);
    REQUIRE(d.command.omega_radps <= w.omega_hi + 1e-12);
  }
}

TEST_CASE("The window samples speed at the paper's 0.5 m/s and keeps both ends", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  Idwa idwa(IdwaConfig{}, VehicleLimits{});
  // v = 40: window [39, 41] -> 39, 39.5, 40, 40.5, 41; omega = 0: [-5, 5] deg/s at 1 deg/s -> 11.
  idwa.step(cruising({2000, 2000}, 0.0), {9000, 2000}, field);
  const auto cs = idwa.candidates();
  REQUIRE(cs.size() == 55);
  CHECK(cs.front().v_mps == Approx(39.0));
  CHECK(cs.back().v_mps == Approx(41.0));
  CHECK(cs.front().omega_radps == Approx(-deg_to_rad(5.0)));
  CHECK(cs[10].omega_radps == Approx(deg_to_rad(5.0)));
  CHECK(cs[11].v_mps == Approx(39.5));
}

TEST_CASE("Scores are eq. 16 over the eq. 17 normalised terms of the admissible candidates", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  const IdwaConfig cfg;
  Idwa idwa(cfg, VehicleLimits{});
  // Near the obstacle cell (centre of (5, 6)) so clearance differs between candidates.
  const Vec2 obstacle = map.grid().center({5, 6});
  const IdwaDecision& d = idwa.step(cruising(obstacle - Vec2{800, 120}, 0.0), obstacle + Vec2{2000, 0}, field);
  double sh = 0, sc = 0, sv = 0;
  int admissible = 0;
  for (const Candidate& c : idwa.candidates()) {
    if (c.rejection != Rejection::none) continue;
    sh += c.heading;
    sc += c.clearance_m;
    sv += c.v_mps;
    ++admissible;
  }
  REQUIRE(admissible == d.stats.admissible);
  REQUIRE(admissible > 1);
  double best = -1;
  double sum_h = 0, sum_c = 0, sum_v = 0;
  for (const Candidate& c : idwa.candidates()) {
    if (c.rejection != Rejection::none) {
      CHECK(c.score == 0.0);
      continue;
    }
    const double expect = cfg.heading_weight * c.heading / sh + cfg.clearance_weight * c.clearance_m / sc + cfg.speed_weight * c.v_mps / sv;
    REQUIRE(c.score == Approx(expect).epsilon(1e-12));
    sum_h += c.heading / sh;
    sum_c += c.clearance_m / sc;
    sum_v += c.v_mps / sv;
    best = std::max(best, c.score);
  }
  // Each normalised term sums to one over the admissible set, so scores sum to the weights' sum.
  CHECK(sum_h == Approx(1.0));
  CHECK(sum_c == Approx(1.0));
  CHECK(sum_v == Approx(1.0));
  REQUIRE(d.best >= 0);
  CHECK(idwa.candidates()[static_cast<std::size_t>(d.best)].score == best);
  // Clearance actually varies here (the test would be vacuous otherwise).
  double cmin = 1e9, cmax = -1;
  for (const Candidate& c : idwa.candidates()) {
    cmin = std::min(cmin, c.clearance_m);
    cmax = std::max(cmax, c.clearance_m);
  }
  CHECK(cmax - cmin > 1.0);
}

TEST_CASE("Heading term is pi minus the end pose's angle to the goal", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  const IdwaConfig cfg;
  Idwa idwa(cfg, VehicleLimits{});
  const VehicleState s = cruising({2000, 2000}, 0.3, 30.0, 0.05);
  const Vec2 goal{2500, 6000};
  idwa.step(s, goal, field);
  for (const Candidate& c : idwa.candidates()) {
    VehicleState e = s;
    for (int k = 0; k < cfg.predict_steps; ++k) e = integrate_arc(e, c.v_mps, c.omega_radps, cfg.predict_dt_s);
    const double bearing = std::atan2(goal.y - e.position_m.y, goal.x - e.position_m.x);
    REQUIRE(c.heading == Approx(kPi - std::abs(wrap_angle(bearing - e.heading_rad))).margin(1e-9));
  }
}

TEST_CASE("IDWA turns toward a goal on its left in open space", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  Idwa idwa(IdwaConfig{}, VehicleLimits{});
  const IdwaDecision& d = idwa.step(cruising({2000, 2000}, 0.0), {2000, 7000}, field);
  CHECK_FALSE(d.fallback);
  CHECK(d.command.omega_radps == Approx(deg_to_rad(5.0)));  // the window's tightest left turn
  CHECK(d.command.v_mps == Approx(41.0));                   // speed term: as fast as allowed
}

TEST_CASE("No admissible rollout comes within the safety radius, braking caps speed", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  const IdwaConfig cfg;
  const VehicleLimits lim;
  Idwa idwa(cfg, lim);
  const Vec2 obstacle = map.grid().center({5, 6});
  Rng rng(11);
  int rejected_safety = 0;
  int rejected_braking = 0;
  for (int i = 0; i < 200; ++i) {
    // Heading at the obstacle from 150..500 m outside its inradius, at speed.
    const double bearing = rng.uniform(-kPi, kPi);
    const double range = 500.0 + rng.uniform(150, 500);
    const Vec2 p = obstacle + Vec2{std::cos(bearing), std::sin(bearing)} * range;
    const VehicleState s = cruising(p, wrap_angle(bearing + kPi + rng.uniform(-0.3, 0.3)), rng.uniform(20, 50));
    const IdwaDecision& d = idwa.step(s, obstacle, field);
    const Window w = idwa.window(s);
    for (const Candidate& c : idwa.candidates()) {
      if (c.rejection == Rejection::safety_radius) ++rejected_safety;
      if (c.rejection == Rejection::braking) ++rejected_braking;
      if (c.rejection != Rejection::none) continue;
      VehicleState e = s;
      for (int k = 0; k < cfg.predict_steps; ++k) {
        e = integrate_arc(e, c.v_mps, c.omega_radps, cfg.predict_dt_s);
        REQUIRE(field.nearest(e.position_m).distance_m >= cfg.safety_radius_m - 1e-6);
      }
      if (c.v_mps > w.v_lo + 1e-9) {
        REQUIRE(c.v_mps <= std::sqrt(2.0 * lim.decel_mps2 * c.clearance_m) + 1e-9);
      }
    }
    REQUIRE(d.stats.rejected_safety + d.stats.rejected_braking + d.stats.admissible == d.stats.candidates);
  }
  // The scenes do exercise both rules.
  CHECK(rejected_safety > 0);
  CHECK(rejected_braking > 0);
}

TEST_CASE("Plain DWA (braking_limit off) drops eq. 14: no braking rejection, the safety radius stays", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  IdwaConfig plain;
  plain.braking_limit = false;
  const VehicleLimits lim;
  Idwa idwa(plain, lim);
  Idwa full(IdwaConfig{}, lim);
  const Vec2 obstacle = map.grid().center({5, 6});
  Rng rng(11);
  int faster_than_braking = 0;
  int full_braking = 0;
  for (int i = 0; i < 200; ++i) {
    const double bearing = rng.uniform(-kPi, kPi);
    const double range = 500.0 + rng.uniform(150, 500);
    const Vec2 p = obstacle + Vec2{std::cos(bearing), std::sin(bearing)} * range;
    const VehicleState s = cruising(p, wrap_angle(bearing + kPi + rng.uniform(-0.3, 0.3)), rng.uniform(20, 50));
    const IdwaDecision& d = idwa.step(s, obstacle, field);
    CHECK(d.stats.rejected_braking == 0);
    full_braking += full.step(s, obstacle, field).stats.rejected_braking;
    const Window w = idwa.window(s);
    for (const Candidate& c : idwa.candidates()) {
      CHECK(c.rejection != Rejection::braking);
      if (c.rejection != Rejection::none) continue;
      if (c.v_mps > w.v_lo + 1e-9 && c.v_mps > std::sqrt(2.0 * lim.decel_mps2 * c.clearance_m) + 1e-9) {
        ++faster_than_braking;
      }
    }
  }
  CHECK(full_braking > 0);         // the same scenes make IDWA reject for braking
  CHECK(faster_than_braking > 0);  // and plain DWA admits those candidates
}

TEST_CASE("heading_to_goal aims eq. 16's heading at the final goal: the turn follows the goal, not the key node", "[idwa]") {
  const Map map = open_map();
  ThreatField field(map);
  IdwaConfig classic;
  classic.heading_to_goal = true;
  Idwa dwa(classic, VehicleLimits{});
  Idwa idwa(IdwaConfig{}, VehicleLimits{});
  const VehicleState s = cruising({2000, 2000}, 0.0);  // heading east, open space

  // Key node to the left (north), final goal to the right (south-east).
  const Vec2 key_node{2000, 7000};
  const Vec2 goal{6000, -2000};
  const IdwaDecision di = idwa.step(s, key_node, goal, field);
  const std::vector<Candidate> ci(idwa.candidates().begin(), idwa.candidates().end());
  const IdwaDecision dd = dwa.step(s, key_node, goal, field);
  REQUIRE_FALSE(di.fallback);
  REQUIRE_FALSE(dd.fallback);
  CHECK(di.command.omega_radps > 0.0);  // IDWA turns left, toward the key node
  CHECK(dd.command.omega_radps < 0.0);  // classic DWA turns right, toward the goal
  // The heading term is measured to the goal with the option, to the key node without it, and
  // nothing else of the candidates changes.
  const double horizon = classic.predict_dt_s * classic.predict_steps;
  REQUIRE(dwa.candidates().size() == ci.size());
  for (std::size_t i = 0; i < ci.size(); ++i) {
    const Candidate& c = dwa.candidates()[i];
    VehicleState e = s;
    for (int k = 0; k < classic.predict_steps; ++k) e = integrate_arc(e, c.v_mps, c.omega_radps, classic.predict_dt_s);
    const auto heading_to = [&](Vec2 target) {
      const double bearing = std::atan2(target.y - e.position_m.y, target.x - e.position_m.x);
      return kPi - std::abs(wrap_angle(bearing - (s.heading_rad + c.omega_radps * horizon)));
    };
    REQUIRE(c.heading == Approx(heading_to(goal)).margin(1e-9));
    REQUIRE(ci[i].heading == Approx(heading_to(key_node)).margin(1e-9));
    REQUIRE(c.v_mps == ci[i].v_mps);
    REQUIRE(c.omega_radps == ci[i].omega_radps);
    REQUIRE(c.rejection == ci[i].rejection);
    REQUIRE(c.clearance_m == ci[i].clearance_m);
  }

  // Key node and goal in the same direction (both north): the same choice either way.
  const Vec2 far_goal{2500, 8000};
  const IdwaDecision si = idwa.step(s, key_node, far_goal, field);
  const IdwaDecision sd = dwa.step(s, key_node, far_goal, field);
  CHECK(si.command.omega_radps > 0.0);
  CHECK(sd.command.omega_radps == si.command.omega_radps);
  CHECK(sd.command.v_mps == si.command.v_mps);
  // With one target for both (holding on a point), the option changes nothing.
  const IdwaDecision hi = idwa.step(s, goal, field);
  const IdwaDecision hd = dwa.step(s, goal, goal, field);
  CHECK(hi.command.omega_radps < 0.0);
  CHECK(hd.command.omega_radps == hi.command.omega_radps);
  CHECK(hd.command.v_mps == hi.command.v_mps);
}

TEST_CASE("heading_to_goal is an IDWA parameter: off by default, 0 or 1 from uav:, anything else named", "[idwa]") {
  CHECK_FALSE(IdwaConfig{}.heading_to_goal);
  CHECK_FALSE(IdwaConfig::paper().heading_to_goal);
  const auto on = idwa_params().apply({{"heading_to_goal", 1.0, 3}}, "s.yaml");
  REQUIRE(on);
  CHECK(on->heading_to_goal);
  CHECK_FALSE(on->validate().has_value());
  const auto off = idwa_params().apply({{"heading_to_goal", 0.0, 3}}, "s.yaml");
  REQUIRE(off);
  CHECK_FALSE(off->heading_to_goal);
  for (const double bad : {0.5, 2.0, -1.0}) {
    const auto r = idwa_params().apply({{"heading_to_goal", bad, 7}}, "s.yaml");
    REQUIRE_FALSE(r);
    const std::string msg = r.error().to_string();
    CHECK(msg.find("s.yaml:7") != std::string::npos);
    CHECK(msg.find("uav.heading_to_goal") != std::string::npos);
  }
}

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
