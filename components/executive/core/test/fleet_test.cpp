// Fleets in the executive core: other vehicles as predicted moving disks in IDWA's clearance and
// rejection, the keep-right rule, the separation hold (docs/executive.md#fleets).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "hexnav/common/vehicle.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/executive/idwa.hpp"

using namespace hexnav;
using namespace hexnav::executive;

namespace {

constexpr double kPi = std::numbers::pi;

Map open_map(int rows = 12, int cols = 24) { return Map(Grid(Layout::hex, rows, cols, 1000.0)); }

VehicleState cruising(Vec2 p, double heading, double v = 40.0) {
  VehicleState s;
  s.position_m = p;
  s.heading_rad = heading;
  s.v_mps = v;
  return s;
}

MovingDisk disk_of(const VehicleState& s, double radius = 150.0) {
  return {s.position_m, Vec2{std::cos(s.heading_rad), std::sin(s.heading_rad)} * s.v_mps, radius};
}

// Every admissible candidate's rollout, re-predicted, keeps the disk's predicted centre at least
// `radius` away at every step.
void check_admissible_keep_separation(const Idwa& idwa, const VehicleState& s, const MovingDisk& m) {
  const IdwaConfig& c = idwa.config();
  int admissible = 0;
  for (const Candidate& cand : idwa.candidates()) {
    if (cand.rejection != Rejection::none) continue;
    ++admissible;
    VehicleState p = s;
    for (int k = 1; k <= c.predict_steps; ++k) {
      p = integrate_arc(p, cand.v_mps, cand.omega_radps, c.predict_dt_s);
      const Vec2 q = m.position_m + m.velocity_mps * (c.predict_dt_s * k);
      REQUIRE(distance(p.position_m, q) >= m.radius_m - 1e-6);
    }
  }
  CHECK(admissible > 0);
}

}  // namespace

TEST_CASE("IDWA rejects rollouts that come within the separation of another vehicle's predicted position", "[idwa][fleet]") {
  const Map map = open_map();
  ThreatField field(map, 4);
  Idwa idwa(IdwaConfig{}, VehicleLimits{});
  const VehicleState me = cruising({4000, 5000}, 0.0, 40.0);
  // Head-on, 550 m ahead at 40 m/s: at 41 m/s both would come within 145 m in the 5 s horizon, at
  // 39 m/s within 155 m.
  const VehicleState other = cruising({4550, 5000}, kPi, 40.0);
  const MovingDisk m = disk_of(other);
  // Alone, IDWA flies straight on at speed.
  const IdwaDecision alone = idwa.step(me, {20000, 5000}, field);
  CHECK(alone.stats.rejected_separation == 0);
  CHECK(alone.command.v_mps > 39.0);
  REQUIRE(idwa.set_moving_disks({&m, 1}) == 1);
  const IdwaDecision& d = idwa.step(me, {20000, 5000}, field);
  CHECK(d.stats.rejected_separation > 0);
  CHECK(d.nearest_vehicle_m == Approx(550.0));
  check_admissible_keep_separation(idwa, me, m);
  // The vehicle slows: the straight-on fast candidates are gone.
  CHECK(d.command.v_mps < alone.command.v_mps);
  // Without the disk again, the same as alone.
  idwa.set_moving_disks({});
  CHECK(idwa.step(me, {20000, 5000}, field).command.v_mps == alone.command.v_mps);
}

TEST_CASE("A vehicle far away, or moving away, changes nothing", "[idwa][fleet]") {
  const Map map = open_map();
  ThreatField field(map, 4);
  Idwa a(IdwaConfig{}, VehicleLimits{});
  Idwa b(IdwaConfig{}, VehicleLimits{});
  const VehicleState me = cruising({4000, 5000}, 0.0, 40.0);
  const MovingDisk far = disk_of(cruising({12000, 9000}, kPi, 40.0));
  b.set_moving_disks({&far, 1});
  const IdwaDecision da = a.step(me, {20000, 5000}, field);
  const IdwaDecision db = b.step(me, {20000, 5000}, field);
  CHECK(db.command.v_mps == da.command.v_mps);
  CHECK(db.command.omega_radps == da.command.omega_radps);
  CHECK(db.stats.rejected_separation == 0);
}

TEST_CASE("Keep right: in a head-on conflict IDWA does not pass the other vehicle on its right", "[idwa][fleet]") {
  const Map map = open_map();
  ThreatField field(map, 4);
  Idwa idwa(IdwaConfig{}, VehicleLimits{});
  // Exactly head-on and slow enough that both sides are safe: only the rule picks the side.
  const VehicleState me = cruising({4000, 5000}, 0.0, 10.0);
  const MovingDisk m = disk_of(cruising({4350, 5000}, kPi, 10.0));  // 250 m at the horizon: in conflict, not in breach
  idwa.set_moving_disks({&m, 1});
  const IdwaDecision& d = idwa.step(me, {20000, 5000}, field);
  CHECK(d.stats.rejected_right_of_way > 0);
  CHECK_FALSE(d.right_of_way_waived);
  REQUIRE(d.best >= 0);
  // The chosen rollout ends right of (or on) the line of sight: it turns clockwise, or not at all.
  CHECK(d.command.omega_radps <= 0.0);
  for (const Candidate& c : idwa.candidates()) {
    if (c.rejection == Rejection::right_of_way) CHECK(c.omega_radps > 0.0);
  }
}

TEST_CASE("The executive treats other vehicles as disks of its fleet's separation, skipping itself", "[executive][fleet]") {
  const Map map = open_map();
  Executive e(map, ExecutiveConfig{});
  e.set_fleet(7, 200.0);
  const Grid& g = map.grid();
  const std::vector<Vec2> path{g.center({5, 2}), g.center({5, 20})};
  REQUIRE(e.set_path(path).ok());
  ExecutiveInputs in;
  in.has_state = true;
  in.now_s = 10.0;
  in.state_stamp_s = 10.0;
  in.state = cruising(g.center({5, 2}), 0.0, 0.0);
  const std::vector<OtherVehicle> others{{7, in.state, 10.0},                                      // itself: skipped
                                         {3, cruising(g.center({5, 5}), kPi, 20.0), 9.5},         // 0.5 s old
                                         {4, cruising({NAN, 0.0}, 0.0, 1.0), 10.0}};              // not finite: skipped
  in.others = others;
  e.step(in);
  const auto disks = e.idwa().moving_disks();
  REQUIRE(disks.size() == 1);
  CHECK(disks[0].radius_m == 200.0);
  // Extrapolated from its stamp to now: 0.5 s at 20 m/s westward.
  CHECK(disks[0].position_m.x == Approx(g.center({5, 5}).x - 10.0));
  CHECK(disks[0].velocity_mps.x == Approx(-20.0));
}

TEST_CASE("Two executives flying head-on keep the separation and both arrive", "[executive][fleet]") {
  const Map map = open_map(6, 24);
  const Grid& g = map.grid();
  ExecutiveConfig cfg;
  Executive a(map, cfg);
  Executive b(map, cfg);
  a.set_fleet(1, 150.0);
  b.set_fleet(2, 150.0);
  const Vec2 west = g.center({3, 2});
  const Vec2 east = g.center({3, 20});
  REQUIRE(a.set_path(std::vector<Vec2>{west, east}).ok());
  REQUIRE(b.set_path(std::vector<Vec2>{east, west}).ok());
  VehicleModel va(cfg.limits, {west, 0.0, 0.0, 0.0});
  VehicleModel vb(cfg.limits, {east, kPi, 0.0, 0.0});
  double min_sep = 1e18;
  int separation_holds = 0;
  bool a_done = false, b_done = false;
  for (int k = 0; k < 20000 && !(a_done && b_done); ++k) {
    const double t = 0.1 * k;
    const std::vector<OtherVehicle> sky{{1, va.state(), t}, {2, vb.state(), t}};
    ExecutiveInputs in;
    in.has_state = true;
    in.now_s = t;
    in.state_stamp_s = t;
    in.others = sky;
    in.state = va.state();
    const ExecutiveOutput oa = a.step(in);
    in.state = vb.state();
    const ExecutiveOutput ob = b.step(in);
    separation_holds += (oa.reason == Reason::separation) + (ob.reason == Reason::separation);
    a_done = oa.mode == Mode::arrived;
    b_done = ob.mode == Mode::arrived;
    if (!a_done) va.step(oa.command, 0.1);
    if (!b_done) vb.step(ob.command, 0.1);
    if (!a_done && !b_done) min_sep = std::min(min_sep, distance(va.state().position_m, vb.state().position_m));
  }
  INFO("separation holds " << separation_holds);
  CHECK(a_done);
  CHECK(b_done);
  CHECK(min_sep >= 150.0);
  CHECK(va.clamped_commands() == 0);
  CHECK(vb.clamped_commands() == 0);
}

namespace {

// fleet-corridor-2's map: two bays joined by a corridor one cell wide and six long.
Map corridor_map() {
  Grid g(Layout::hex, 5, 16, 1000.0);
  Map m(g);
  const char* rows[] = {".....######.....", ".....######.....", "................", ".....######.....", ".....######....."};
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 16; ++c)
      if (rows[r][c] == '#') m.set_obstacle({r, c}, true);
  return m;
}

struct Duel {
  bool a_arrived = false, b_arrived = false;
  double min_sep_m = 1e18;
  double t_s = 0.0;
  std::uint64_t a_give_ways = 0, b_give_ways = 0;
  int a_replans = 0, b_replans = 0;
};

// Vehicles 1 and 2 head-on through the corridor, closed loop, as the DDS services fly it in real
// time: each sees the other's state one period old with probability p_stale (stamped then, so
// extrapolated), and flies its previous command for a period with probability p_late (the new
// one came after the vehicle's step). A replan is answered with the rest of the path from where
// the vehicle is (the planner does not see vehicles).
Duel corridor_duel(const ExecutiveConfig& cfg, unsigned seed, double p_stale, double p_late) {
  const Map map = corridor_map();
  const Grid& g = map.grid();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Executive a(map, cfg), b(map, cfg);
  a.set_fleet(1, 150.0);
  b.set_fleet(2, 150.0);
  std::vector<Vec2> pa{g.center({0, 1}), g.center({2, 2}), g.center({2, 13}), g.center({4, 14})};
  std::vector<Vec2> pb{g.center({0, 14}), g.center({2, 13}), g.center({2, 2}), g.center({4, 1})};
  REQUIRE(a.set_path(pa).ok());
  REQUIRE(b.set_path(pb).ok());
  const auto bearing = [](Vec2 from, Vec2 to) { return std::atan2(to.y - from.y, to.x - from.x); };
  VehicleModel va(cfg.limits, {pa[0], bearing(pa[0], pa[1]), 0.0, 0.0});
  VehicleModel vb(cfg.limits, {pb[0], bearing(pb[0], pb[1]), 0.0, 0.0});
  VehicleState a_was = va.state(), b_was = vb.state();
  VelocityCommand ca{}, cb{};
  const auto answer = [](Executive& e, const ExecutiveOutput& o, std::vector<Vec2>& path, Vec2 here) {
    if (!o.replan_requested) return;
    std::vector<Vec2> rest{here};
    for (std::size_t i = static_cast<std::size_t>(o.key_node); i < path.size(); ++i) rest.push_back(path[i]);
    path = rest;
    REQUIRE(e.set_path(path).ok());
  };
  Duel d;
  bool a_done = false, b_done = false;
  for (int k = 0; k < 8000 && !(a_done && b_done); ++k) {
    const double t = 0.1 * k;
    const bool sa = u01(rng) < p_stale, sb = u01(rng) < p_stale;
    const std::vector<OtherVehicle> sky_a{{2, sb ? b_was : vb.state(), sb ? t - 0.1 : t}};
    const std::vector<OtherVehicle> sky_b{{1, sa ? a_was : va.state(), sa ? t - 0.1 : t}};
    ExecutiveInputs in;
    in.has_state = true;
    in.now_s = t;
    in.state_stamp_s = t;
    in.others = b_done ? std::span<const OtherVehicle>{} : std::span<const OtherVehicle>(sky_a);
    in.state = va.state();
    const ExecutiveOutput oa = a.step(in);
    in.others = a_done ? std::span<const OtherVehicle>{} : std::span<const OtherVehicle>(sky_b);
    in.state = vb.state();
    const ExecutiveOutput ob = b.step(in);
    answer(a, oa, pa, va.state().position_m);
    answer(b, ob, pb, vb.state().position_m);
    d.a_arrived = oa.mode == Mode::arrived;
    d.b_arrived = ob.mode == Mode::arrived;
    a_done = d.a_arrived || oa.reason == Reason::replan_limit;
    b_done = d.b_arrived || ob.reason == Reason::replan_limit;
    a_was = va.state();
    b_was = vb.state();
    if (!(u01(rng) < p_late)) ca = oa.command;
    if (!(u01(rng) < p_late)) cb = ob.command;
    if (!a_done) va.step(ca, 0.1);
    if (!b_done) vb.step(cb, 0.1);
    if (!a_done && !b_done) d.min_sep_m = std::min(d.min_sep_m, distance(va.state().position_m, vb.state().position_m));
    d.t_s = t;
  }
  d.a_give_ways = a.counters().give_ways;
  d.b_give_ways = b.counters().give_ways;
  d.a_replans = a.replans();
  d.b_replans = b.replans();
  return d;
}

}  // namespace

TEST_CASE("A standoff in the corridor under real-time timing: vehicle 2 gives way to vehicle 1, both arrive, no replan", "[executive][fleet]") {
  // Without giving way (the rule off) these seeds end in a standoff: both vehicles face to face
  // just beyond the separation, replanning around each other until replan_limit.
  ExecutiveConfig off;
  off.give_way_after_s = 1e9;
  int stuck = 0;
  for (unsigned seed : {7u, 20u, 30u}) {
    const Duel d = corridor_duel(off, seed, 0.3, 0.3);
    stuck += !(d.a_arrived && d.b_arrived);
  }
  CHECK(stuck >= 2);
  // With it (the default), every seed: both arrive, the separation kept, vehicle 2 gave way and
  // vehicle 1 (the lower id: right of way) never did, and no standoff cost a replan.
  const ExecutiveConfig on;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Duel d = corridor_duel(on, seed, 0.3, 0.3);
    INFO("seed " << seed << ": t " << d.t_s << " s, min separation " << d.min_sep_m << " m, give ways " << d.a_give_ways << "/"
                 << d.b_give_ways << ", replans " << d.a_replans << "/" << d.b_replans);
    CHECK(d.a_arrived);
    CHECK(d.b_arrived);
    CHECK(d.min_sep_m >= 150.0);
    CHECK(d.a_give_ways == 0);
    CHECK(d.b_give_ways >= 1);
    CHECK(d.a_replans == 0);
    CHECK(d.b_replans == 0);
  }
}
