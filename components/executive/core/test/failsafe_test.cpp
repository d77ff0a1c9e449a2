// Fail-safe flight in the core (docs/executive.md#fail-safe-flight): unanswered replans end in a
// stated hold, a restarted executive resumes at the right key node, ground-station commands.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "hexnav/executive/executive.hpp"

using namespace hexnav;
using namespace hexnav::executive;

namespace {

// 12 x 12 open hex map (one obstacle); key nodes along row 2 then up.
struct World {
  Map map{Grid(Layout::hex, 12, 12, 1000.0)};
  std::vector<Vec2> path;
  World() {
    map.set_obstacle({10, 10});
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

TEST_CASE("An unanswered replan request is asked again replan_retries times, then a stated hold", "[executive][failsafe]") {
  World w;
  ExecutiveConfig cfg;
  cfg.replan_timeout_s = 5.0;
  cfg.replan_retries = 2;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  e.step(at(0.0, w.path[0]));
  REQUIRE(e.report_popup(7, w.path[1], 600.0));
  REQUIRE(e.step(at(0.1, w.path[0])).replan_requested);
  CHECK(e.replan_request().id == 1);
  CHECK(e.replan_request().retry == 0);
  // Within the timeout: waiting.
  CHECK_FALSE(e.step(at(5.0, w.path[0])).replan_requested);
  // Past it: asked again, a new id, same reason, from where the vehicle is now.
  const Vec2 moved = w.path[0] + Vec2{50, 0};
  const ExecutiveOutput& r1 = e.step(at(5.2, moved));
  CHECK(r1.replan_requested);
  CHECK(r1.reason == Reason::replan_pending);
  CHECK(e.replan_request().id == 2);
  CHECK(e.replan_request().retry == 1);
  CHECK(e.replan_request().reason == Reason::key_node_covered);
  CHECK(e.replan_request().from_m == moved);
  CHECK(e.step(at(10.3, moved)).replan_requested);
  CHECK(e.replan_request().id == 3);
  CHECK(e.counters().replan_retries == 2);
  CHECK(e.replans() == 1);  // retries are not new replans (max_replans)
  // The last retry unanswered: holding with the reason, no more requests.
  const ExecutiveOutput& h = e.step(at(15.4, moved));
  CHECK_FALSE(h.replan_requested);
  CHECK(h.mode == Mode::holding);
  CHECK(h.reason == Reason::replan_unanswered);
  CHECK(e.counters().replans_unanswered == 1);
  CHECK(e.step(at(100.0, moved)).reason == Reason::replan_unanswered);
  // A late answer still flies.
  const std::vector<Vec2> detour{moved, w.map.grid().center({6, 2}), w.path[2]};
  REQUIRE(e.set_path(detour).ok());
  const ExecutiveOutput& f = e.step(at(100.1, moved));
  CHECK(f.mode == Mode::following);
  CHECK(f.local_goal_m == detour[1]);
}

TEST_CASE("RESUME after replan_unanswered asks again with a fresh set of retries", "[executive][failsafe]") {
  World w;
  ExecutiveConfig cfg;
  cfg.replan_timeout_s = 1.0;
  cfg.replan_retries = 0;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  e.step(at(0.0, w.path[0]));
  e.report_popup(7, w.path[1], 600.0);
  REQUIRE(e.step(at(0.1, w.path[0])).replan_requested);
  CHECK(e.step(at(1.2, w.path[0])).reason == Reason::replan_unanswered);
  CHECK(e.command(FlightCommandKind::resume).ok());
  const ExecutiveOutput& o = e.step(at(1.3, w.path[0]));
  CHECK(o.replan_requested);
  CHECK(o.reason == Reason::replan_pending);
  CHECK(e.replan_request().id == 2);
}

TEST_CASE("resume_key_node: the next key node along the path from where the vehicle is", "[executive][failsafe]") {
  const std::vector<Vec2> p{{0, 0}, {4000, 0}, {4000, 4000}, {8000, 4000}};
  CHECK(resume_key_node(p, {50, 30}, 200.0) == 1);      // at the start
  CHECK(resume_key_node(p, {2500, 120}, 200.0) == 1);   // on the first leg
  CHECK(resume_key_node(p, {4100, 1500}, 200.0) == 2);  // on the second
  CHECK(resume_key_node(p, {6000, 3900}, 200.0) == 3);  // on the last
  CHECK(resume_key_node(p, {9000, 4000}, 200.0) == 3);  // past the goal: the goal
  CHECK(resume_key_node(std::vector<Vec2>{{0, 0}}, {500, 0}, 200.0) == 0);
}

TEST_CASE("An executive that starts during a mission resumes at the next unflown key node", "[executive][failsafe]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  REQUIRE(e.set_path(w.path).ok());
  // The vehicle is on the second leg (a restart): key node 2, not 1, and the sub-paths before count.
  const Vec2 mid = (w.path[1] + w.path[2]) * 0.5;
  const ExecutiveOutput& o = e.step(at(300.0, mid));
  CHECK(o.mode == Mode::following);
  CHECK(o.key_node == 2);
  CHECK(o.local_goal_m == w.path[2]);
  CHECK(o.subpath == 1);
  // Later paths (replans) start where the vehicle is: key node 1.
  const std::vector<Vec2> replan{mid, w.map.grid().center({7, 3}), w.path[2]};
  REQUIRE(e.set_path(replan).ok());
  CHECK(e.step(at(300.1, mid)).key_node == 1);
}

TEST_CASE("A restarted executive numbers its requests above the plan it flies", "[executive][failsafe]") {
  World w;
  ExecutiveConfig cfg;
  cfg.max_replans = 4;
  Executive e(w.map, cfg);
  REQUIRE(e.set_path(w.path).ok());
  e.continue_numbering(4);  // plan 4 answered request 3
  e.step(at(0.0, w.path[0]));
  e.report_popup(7, w.path[1], 600.0);
  REQUIRE(e.step(at(0.1, w.path[0])).replan_requested);
  CHECK(e.replan_request().id == 4);
  CHECK(e.replans() == 4);
  e.continue_numbering(2);  // never backwards
  CHECK(e.replan_request().id == 4);
}

TEST_CASE("Ground-station HOLD holds in place until RESUME, ABORT ends the flight", "[executive][failsafe]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  REQUIRE(e.set_path(w.path).ok());
  CHECK(e.step(at(0.0, w.path[0])).mode == Mode::following);
  CHECK(e.command(FlightCommandKind::hold).ok());
  const ExecutiveOutput& h = e.step(at(0.1, w.path[0]));
  CHECK(h.mode == Mode::holding);
  CHECK(h.reason == Reason::hold_commanded);
  // A long hold is not a blocked sub-path: no replan.
  for (int i = 2; i < 1000; ++i) REQUIRE_FALSE(e.step(at(0.1 * i, w.path[0])).replan_requested);
  CHECK(e.step(at(100.0, w.path[0])).reason == Reason::hold_commanded);
  CHECK(e.command(FlightCommandKind::resume).ok());
  CHECK(e.step(at(100.1, w.path[0])).mode == Mode::following);
  CHECK(e.command(FlightCommandKind::abort).ok());
  CHECK(e.step(at(100.2, w.path[0])).mode == Mode::aborted);
  CHECK(e.last().reason == Reason::abort_requested);
  // The flight has ended: every command is refused.
  CHECK(std::string_view(e.command(FlightCommandKind::resume).error().what) == "the flight has ended");
  CHECK(e.counters().commands_accepted == 3);
  CHECK(e.counters().commands_rejected == 1);
}

TEST_CASE("threats_unknown (a threat the caller's table could not keep) holds in place until it clears, with no replan", "[executive][failsafe][security]") {
  World w;
  Executive e(w.map, ExecutiveConfig{});
  REQUIRE(e.set_path(w.path).ok());
  CHECK(e.step(at(0.0, w.path[0])).mode == Mode::following);
  ExecutiveInputs in = at(0.1, w.path[0]);
  in.threats_unknown = true;
  const ExecutiveOutput& h = e.step(in);
  CHECK(h.mode == Mode::holding);
  CHECK(h.reason == Reason::threats_unknown);
  for (int i = 2; i < 1000; ++i) {
    in = at(0.1 * i, w.path[0]);
    in.threats_unknown = true;
    REQUIRE_FALSE(e.step(in).replan_requested);
  }
  CHECK(e.last().reason == Reason::threats_unknown);
  CHECK(e.step(at(100.1, w.path[0])).mode == Mode::following);
  // A ground station's RESUME does not end it: only the table can.
  in = at(100.2, w.path[0]);
  in.threats_unknown = true;
  CHECK(e.command(FlightCommandKind::resume).ok());
  CHECK(e.step(in).reason == Reason::threats_unknown);
}

TEST_CASE("NEW_GOAL asks for a path to the goal, bad goals are refused with a reason", "[executive][failsafe]") {
  World w;
  ExecutiveConfig cfg;
  cfg.max_replans = 0;  // a commanded goal is not a replan of the flight's own
  Executive e(w.map, cfg);
  CHECK(std::string_view(e.command(FlightCommandKind::new_goal, w.path[2]).error().what) == "no path flown yet (no mission under way)");
  REQUIRE(e.set_path(w.path).ok());
  e.step(at(0.0, w.path[0]));
  CHECK(std::string_view(e.command(FlightCommandKind::new_goal, {std::nan(""), 0.0}).error().what) == "goal_m is not finite");
  CHECK(std::string_view(e.command(FlightCommandKind::new_goal, {-1e6, 0.0}).error().what) == "goal_m is off the map");
  CHECK(std::string_view(e.command(FlightCommandKind::new_goal, w.map.grid().center({10, 10})).error().what) == "goal_m is in an obstacle cell");
  CHECK(e.counters().commands_rejected == 4);
  const Vec2 goal = w.map.grid().center({9, 2});
  CHECK(e.command(FlightCommandKind::new_goal, goal).ok());
  const ExecutiveOutput& o = e.step(at(0.1, w.path[0]));
  CHECK(o.replan_requested);
  CHECK(o.reason == Reason::replan_pending);
  CHECK(e.replan_request().reason == Reason::new_goal);
  CHECK(e.replan_request().has_goal);
  CHECK(e.replan_request().goal_m == goal);
  // Its answer ends at the new goal, where the flight arrives.
  REQUIRE(e.set_path(std::vector<Vec2>{w.path[0], goal}).ok());
  CHECK(e.step(at(0.2, w.path[0])).local_goal_m == goal);
  CHECK(e.step(at(0.3, goal)).mode == Mode::arrived);
}
