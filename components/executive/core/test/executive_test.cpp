#include "hexnav/executive/executive.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using namespace hexnav;
using namespace hexnav::executive;

namespace {

// 12 x 12 open hex map; key nodes along row 2 then up.
struct World {
  Map map{Grid(Layout::hex, 12, 12, 1000.0)};
  std::vector<Vec2> path;
  World() {
    const Grid& g = map.grid();
    path = {g.center({2, 1}), g.center({2, 5}), g.center({8, 8})};
  }
};

ExecutiveInputs at(double t, Vec2 p, double heading = 0.0, double v = 30.0) {
  ExecutiveInputs in;
  in.now_s = t;
  in.has_state = true;
  in.state.position_m = p;
  in.state.heading_rad = heading;
  in.state.v_mps = v;
  in.state_stamp_s = t;
  return in;
}

}  // namespace

TEST_CASE("Mode table: idle until a path, then following", "[executive]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  CHECK(e.step(at(0.0, w.path[0])).mode == Mode::idle);
  REQUIRE(e.set_path(w.path).ok());
  const ExecutiveOutput& o = e.step(at(0.1, w.path[0]));
  CHECK(o.mode == Mode::following);
  CHECK(o.key_node == 1);  // key node 0 is where the vehicle is
  CHECK(o.local_goal_m == w.path[1]);
  CHECK(o.idwa_ran);
}

TEST_CASE("idwa.heading_to_goal steers IDWA's heading at the path's last node, the key-node logic unchanged", "[executive]") {
  World w;
  // Key node 1 is straight ahead (east, row 2), the goal up and to the right (row 8): a left turn.
  ExecutiveConfig classic;
  classic.idwa.heading_to_goal = true;
  Executive idwa(w.map, ExecutiveConfig{});
  Executive dwa(w.map, classic);
  REQUIRE(idwa.set_path(w.path).ok());
  REQUIRE(dwa.set_path(w.path).ok());
  const ExecutiveOutput i = idwa.step(at(0.1, w.path[0]));
  const ExecutiveOutput d = dwa.step(at(0.1, w.path[0]));
  REQUIRE(i.mode == Mode::following);
  REQUIRE(d.mode == Mode::following);
  CHECK(std::abs(i.command.omega_radps) < deg_to_rad(1.5));  // holds the course for the key node
  CHECK(d.command.omega_radps > deg_to_rad(2.0));             // turns left, for the goal
  // The mode logic still flies to the key node.
  CHECK(d.key_node == 1);
  CHECK(d.local_goal_m == w.path[1]);
  CHECK(i.local_goal_m == w.path[1]);
}

TEST_CASE("Mode table: stale state holds and brakes, fresh state resumes", "[executive]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  REQUIRE(e.set_path(w.path).ok());
  const ExecutiveOutput& first = e.step(at(0.0, w.path[0], 0.0, 30.0));
  const double v0 = first.command.v_mps;
  ExecutiveInputs stale = at(1.0, w.path[0]);
  stale.state_stamp_s = 0.5;  // 0.5 s old > 0.35 s timeout
  const ExecutiveOutput& o = e.step(stale);
  CHECK(o.mode == Mode::holding);
  CHECK(o.reason == Reason::state_stale);
  CHECK_FALSE(o.idwa_ran);
  CHECK(o.command.v_mps == Approx(v0 - 10.0 * 0.1));  // open-loop max braking
  ExecutiveInputs none;
  none.now_s = 1.1;
  CHECK(e.step(none).reason == Reason::state_stale);
  CHECK(e.counters().stale_ticks == 2);
  CHECK(e.step(at(1.2, w.path[0])).mode == Mode::following);
}

TEST_CASE("Mode table: invalid state (NaN, out of range, from the future) holds and is counted", "[executive]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  REQUIRE(e.set_path(w.path).ok());
  e.step(at(0.0, w.path[0]));
  ExecutiveInputs nan = at(0.1, w.path[0]);
  nan.state.heading_rad = std::nan("");
  CHECK(e.step(nan).reason == Reason::state_invalid);
  ExecutiveInputs fast = at(0.2, w.path[0], 0.0, 500.0);
  CHECK(e.step(fast).reason == Reason::state_invalid);
  ExecutiveInputs future = at(0.3, w.path[0]);
  future.state_stamp_s = 5.0;
  CHECK(e.step(future).reason == Reason::state_invalid);
  ExecutiveInputs far = at(0.4, {1e8, 0.0});
  CHECK(e.step(far).mode == Mode::holding);
  CHECK(e.counters().invalid_states == 4);
  CHECK(e.step(at(0.5, w.path[0])).mode == Mode::following);
}

TEST_CASE("Key nodes are switched inside the acceptance radius, the goal ends in arrived", "[executive]") {
  World w;
  ExecutiveConfig cfg;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  CHECK(e.step(at(0.0, w.path[0])).subpath == 0);
  // Just outside, then inside the acceptance radius of key node 1.
  CHECK(e.step(at(0.1, w.path[1] - Vec2{cfg.acceptance_radius_m + 5, 0})).key_node == 1);
  const ExecutiveOutput& o = e.step(at(0.2, w.path[1] - Vec2{cfg.acceptance_radius_m - 5, 0}));
  CHECK(o.key_node == 2);
  CHECK(o.subpath == 1);
  CHECK(o.mode == Mode::following);
  const ExecutiveOutput& a = e.step(at(0.3, w.path[2] + Vec2{0, 50}));
  CHECK(a.mode == Mode::arrived);
  CHECK(a.subpath == 2);
  CHECK(e.counters().key_nodes_reached == 2);
  // Terminal: stays arrived and brakes.
  const double v = a.command.v_mps;
  const ExecutiveOutput& b = e.step(at(0.4, w.path[0]));
  CHECK(b.mode == Mode::arrived);
  CHECK(b.command.v_mps <= v);
}

TEST_CASE("Mode table: abort is terminal", "[executive]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  REQUIRE(e.set_path(w.path).ok());
  e.step(at(0.0, w.path[0]));
  ExecutiveInputs in = at(0.1, w.path[0]);
  in.abort = true;
  CHECK(e.step(in).mode == Mode::aborted);
  CHECK(e.step(at(0.2, w.path[0])).mode == Mode::aborted);
}

TEST_CASE("A pop-up on the next key node asks for a new path and holds until it comes", "[executive]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  REQUIRE(e.set_path(w.path).ok());
  e.step(at(0.0, w.path[0]));
  REQUIRE(e.report_popup(7, w.path[1] + Vec2{100, 0}, 600.0));
  const ExecutiveOutput& o = e.step(at(0.1, w.path[0]));
  CHECK(o.replan_requested);
  CHECK(o.mode == Mode::holding);
  CHECK(o.reason == Reason::replan_pending);
  CHECK(e.replan_request().reason == Reason::key_node_covered);
  CHECK(e.replan_request().id == 1);
  CHECK(e.replan_request().from_m == w.path[0]);
  // Still pending next tick: no second request.
  CHECK_FALSE(e.step(at(0.2, w.path[0])).replan_requested);
  CHECK(e.replans() == 1);
  // The new path avoids the pop-up.
  const std::vector<Vec2> detour{w.path[0], w.map.grid().center({6, 2}), w.path[2]};
  REQUIRE(e.set_path(detour).ok());
  const ExecutiveOutput& r = e.step(at(0.3, w.path[0]));
  CHECK(r.mode == Mode::following);
  CHECK(r.local_goal_m == detour[1]);
}

TEST_CASE("No path from the planner holds with a reason, the replan limit does too", "[executive]") {
  World w;
  ExecutiveConfig cfg;
  cfg.max_replans = 1;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  e.report_popup(1, w.path[1], 500.0);
  CHECK(e.step(at(0.0, w.path[0])).replan_requested);
  e.path_unavailable();
  const ExecutiveOutput& o = e.step(at(0.1, w.path[0]));
  CHECK(o.mode == Mode::holding);
  CHECK(o.reason == Reason::no_path);
  // An operator's new path that still ends on a covered node: the limit is reached.
  REQUIRE(e.set_path(w.path).ok());
  const ExecutiveOutput& l = e.step(at(0.2, w.path[0]));
  CHECK(l.mode == Mode::holding);
  CHECK(l.reason == Reason::replan_limit);
  CHECK(e.replans() == 1);
}

TEST_CASE("A sub-path without progress for block_timeout_s asks for a new path", "[executive]") {
  World w;
  ExecutiveConfig cfg;
  cfg.block_timeout_s = 5.0;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  double t = 0.0;
  // The vehicle "circles" at the same place: no approach to key node 1.
  for (; t < 5.0; t += 0.1) REQUIRE_FALSE(e.step(at(t, w.path[0])).replan_requested);
  bool asked = false;
  for (int i = 0; i < 5 && !asked; ++i, t += 0.1) asked = e.step(at(t, w.path[0])).replan_requested;
  CHECK(asked);
  CHECK(e.replan_request().reason == Reason::subpath_blocked);
}

TEST_CASE("Mode avoiding while a known pop-up is within avoid_range_m", "[executive]") {
  World w;
  ExecutiveConfig cfg;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  const Vec2 p = w.path[0] + Vec2{500, 0};
  CHECK(e.step(at(0.0, p)).mode == Mode::following);
  e.report_popup(3, p + Vec2{0, 900}, 400.0);  // edge 500 m away < 600 m
  CHECK(e.step(at(0.1, p)).mode == Mode::avoiding);
  e.withdraw_popup(3);
  CHECK(e.known_popups().empty());
  CHECK(e.step(at(0.2, p)).mode == Mode::following);
}

TEST_CASE("Bad threat reports and paths are rejected and counted", "[executive]") {
  World w;
  ExecutiveConfig cfg;
  cfg.popup_capacity = 2;
  Executive e(w.map, cfg);
  CHECK_FALSE(e.report_popup(1, {std::nan(""), 0.0}, 100.0));
  CHECK_FALSE(e.report_popup(1, {0.0, 0.0}, -5.0));
  CHECK_FALSE(e.report_popup(1, {0.0, 0.0}, std::numeric_limits<double>::infinity()));
  CHECK_FALSE(e.report_popup(-1, {0.0, 0.0}, 100.0));
  CHECK(e.report_popup(1, {0.0, 0.0}, 100.0));
  CHECK(e.report_popup(2, {10.0, 0.0}, 100.0));
  CHECK_FALSE(e.report_popup(3, {20.0, 0.0}, 100.0));  // full
  CHECK(e.report_popup(2, {30.0, 0.0}, 200.0));        // a known id moves
  CHECK(e.known_popups().size() == 2);
  CHECK(e.known_popups()[1].radius_m == 200.0);
  CHECK(e.counters().rejected_threats == 5);
  const Result<void, StaticError> empty = e.set_path({});
  REQUIRE_FALSE(empty.ok());
  CHECK(std::string(empty.error().what) == "the path has no key nodes");
  const std::vector<Vec2> bad{{0, 0}, {std::nan(""), 1}};
  const Result<void, StaticError> nan = e.set_path(bad);
  REQUIRE_FALSE(nan.ok());
  CHECK(std::string(nan.error().what) == "a key node is not finite");
  CHECK(nan.error().kind == ErrorKind::invalid_argument);
  CHECK(e.counters().rejected_paths == 2);
}

TEST_CASE("uav overrides set parameters and report unknown names and bad values with their line", "[executive]") {
  const std::vector<UavOverride> ok{{"v_max_mps", 40.0, 3}, {"omega_max_degps", 30.0, 4}, {"predict_steps", 40, 5}};
  const Result<ExecutiveConfig> c = ExecutiveConfig::from_overrides(ok, "s.yaml");
  REQUIRE(c.ok());
  CHECK(c->limits.v_max_mps == 40.0);
  CHECK(c->limits.omega_max_radps == Approx(deg_to_rad(30.0)));
  CHECK(c->idwa.predict_steps == 40);

  const auto unknown = ExecutiveConfig::from_overrides({{"vmax", 40.0, 7}}, "s.yaml");
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().where == "s.yaml:7");
  CHECK(unknown.error().what.find("unknown uav parameter 'vmax'") != std::string::npos);

  const auto frac = ExecutiveConfig::from_overrides({{"predict_steps", 2.5, 9}}, "s.yaml");
  REQUIRE_FALSE(frac.ok());
  CHECK(frac.error().where == "s.yaml:9");

  const auto range = ExecutiveConfig::from_overrides({{"v_min_mps", 10.0, 2}, {"v_max_mps", 5.0, 3}}, "s.yaml");
  REQUIRE_FALSE(range.ok());
  CHECK(range.error().where == "s.yaml:2");
  CHECK(range.error().what.find("v_min_mps") != std::string::npos);

  const auto deg = ExecutiveConfig::from_overrides({{"omega_max_degps", -1.0, 6}}, "s.yaml");
  REQUIRE_FALSE(deg.ok());
  CHECK(deg.error().where == "s.yaml:6");
}

TEST_CASE("A vehicle that moves less than stall_speed_mps x stall_timeout_s asks for a new path", "[executive]") {
  World w;
  ExecutiveConfig cfg;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  double t = 0.0;
  // Creeping toward the key node at 0.5 m/s: the progress monitor would wait 60 s, but 5 m in
  // 10 s says IDWA is stuck.
  Vec2 p = w.path[0];
  for (; t < cfg.stall_timeout_s; t += 0.1) {
    REQUIRE_FALSE(e.step(at(t, p, 0.0, 0.5)).replan_requested);
    p = p + Vec2{0.05, 0.0};
  }
  bool asked = false;
  for (int i = 0; i < 3 && !asked; ++i, t += 0.1) asked = e.step(at(t, p, 0.0, 0.5)).replan_requested;
  CHECK(asked);
  CHECK(e.replan_request().reason == Reason::subpath_blocked);
  // Moving at a few m/s never trips it, even without getting closer to the key node.
  Executive f(w.map, cfg);
  REQUIRE(f.set_path(w.path).ok());
  Vec2 q = w.path[0];
  for (t = 0.0; t < 2 * cfg.stall_timeout_s; t += 0.1) {
    REQUIRE_FALSE(f.step(at(t, q, 0.0, 3.0)).replan_requested);
    q = q + Vec2{0.0, 0.3};
  }
}

TEST_CASE("Time without a vehicle state does not count as time without progress", "[executive]") {
  World w;
  ExecutiveConfig cfg;
  cfg.block_timeout_s = 5.0;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  e.step(at(0.0, w.path[0]));
  ExecutiveInputs none;
  for (double t = 0.1; t < 20.0; t += 0.1) {
    none.now_s = t;
    REQUIRE(e.step(none).reason == Reason::state_stale);
  }
  // Back after 20 s > block_timeout_s: flies on, no replan at once.
  CHECK_FALSE(e.step(at(20.0, w.path[0])).replan_requested);
  CHECK(e.last().mode == Mode::following);
}

TEST_CASE("ExecutiveConfig rejects a sampling that would make the window huge", "[executive]") {
  ExecutiveConfig c;
  c.idwa.omega_resolution_radps = 1e-9;
  REQUIRE_FALSE(c.validate().ok());
  CHECK(error_text(c.validate()).find("20000 candidates") != std::string::npos);
  const auto r = ExecutiveConfig::from_overrides({{"omega_resolution_degps", 1e-7, 4}}, "s.yaml");
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().what.find("20000") != std::string::npos);
}

TEST_CASE("A run of executives: continue_run carries the counters on, each executive's own start at zero", "[executive]") {
  World w;
  Executive first(w.map, ExecutiveConfig{});
  REQUIRE(first.set_path(w.path).ok());
  first.step(at(0.0, w.path[0]));
  ExecutiveInputs stale = at(1.0, w.path[0]);
  stale.state_stamp_s = 0.0;
  first.step(stale);
  first.step(stale);
  REQUIRE(first.counters().stale_ticks == 2);
  Executive second(w.map, ExecutiveConfig{});
  second.continue_run(first);
  CHECK(second.counters().stale_ticks == 0);
  CHECK(second.run_counters().executive.stale_ticks == 2);
  CHECK(second.run_counters().executive.ticks == 3);
  CHECK(second.run_counters().idwa.cycles == first.idwa().counters().cycles);
  second.step(stale);
  CHECK(second.run_counters().executive.stale_ticks == 3);
  // A third continues the second's run, the first's included.
  Executive third(w.map, ExecutiveConfig{});
  third.continue_run(second);
  CHECK(third.run_counters().executive.stale_ticks == 3);
  CHECK(third.run_counters().executive.ticks == 4);
}
