// IDWA (idwa.cpp): the paper's values, the dynamic window, eq. 16-17's scores, heading to the goal.
// Safety (safety radius, braking, escapes from inside a threat) is in idwa_safety_test.cpp.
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
  CHECK(c.validate().ok());
}

TEST_CASE("IdwaConfig::validate names the offending field", "[idwa]") {
  IdwaConfig c;
  c.clearance_cap_m = 50.0;  // below the safety radius
  REQUIRE_FALSE(c.validate().ok());
  CHECK(error_text(c.validate()).rfind("clearance_cap_m", 0) == 0);
  c = {};
  c.predict_steps = 0;
  CHECK(error_text(c.validate()).rfind("predict_steps", 0) == 0);
  c = {};
  c.heading_weight = std::nan("");
  CHECK(error_text(c.validate()).rfind("heading_weight", 0) == 0);
  c = {};
  c.sweep_steps = 60;
  CHECK(error_text(c.validate()).rfind("sweep_steps", 0) == 0);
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
  CHECK(on->validate().ok());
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
