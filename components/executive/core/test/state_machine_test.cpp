// The executive's state machine (state_machine.hpp, docs/executive.md#the-transition-table):
// the table entry by entry, the event decided for every combination of the guards, and every
// mode x event the executive can meet, driven through Executive::step.

#include "hexnav/executive/state_machine.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "hexnav/executive/executive.hpp"

using namespace hexnav;
using namespace hexnav::executive;

namespace {

constexpr Mode kModes[] = {Mode::idle, Mode::following, Mode::avoiding, Mode::holding, Mode::arrived, Mode::aborted};
constexpr Event kEvents[] = {Event::abort,          Event::state_stale, Event::state_invalid,  Event::no_path_yet, Event::goal_reached,
                             Event::replan_pending, Event::dead_end,    Event::threats_unknown, Event::hold_commanded, Event::give_way,
                             Event::separation,     Event::popup_near,  Event::clear};

// The table as docs/executive.md#the-transition-table gives it, for the modes that have not ended
// (columns: idle, following, avoiding, holding). Every event from arrived or aborted is "ended".
struct Row {
  Event event;
  Mode to[4];
  const char* name[4];
};
const Row kExpected[] = {
    {Event::abort, {Mode::aborted, Mode::aborted, Mode::aborted, Mode::aborted}, {"abort", "abort", "abort", "abort"}},
    {Event::state_stale,
     {Mode::idle, Mode::holding, Mode::holding, Mode::holding},
     {"wait_for_state", "brake_blind", "brake_blind", "brake_blind"}},
    {Event::state_invalid,
     {Mode::idle, Mode::holding, Mode::holding, Mode::holding},
     {"wait_for_state", "brake_blind", "brake_blind", "brake_blind"}},
    {Event::no_path_yet,
     {Mode::idle, Mode::idle, Mode::idle, Mode::idle},
     {"wait_for_path", "wait_for_path", "wait_for_path", "wait_for_path"}},
    {Event::goal_reached, {Mode::arrived, Mode::arrived, Mode::arrived, Mode::arrived}, {"arrive", "arrive", "arrive", "arrive"}},
    {Event::replan_pending,
     {Mode::holding, Mode::holding, Mode::holding, Mode::holding},
     {"hold_for_path", "hold_for_path", "hold_for_path", "hold_for_path"}},
    {Event::dead_end,
     {Mode::holding, Mode::holding, Mode::holding, Mode::holding},
     {"hold_dead_end", "hold_dead_end", "hold_dead_end", "hold_dead_end"}},
    {Event::threats_unknown,
     {Mode::holding, Mode::holding, Mode::holding, Mode::holding},
     {"hold_threats_unknown", "hold_threats_unknown", "hold_threats_unknown", "hold_threats_unknown"}},
    {Event::hold_commanded,
     {Mode::holding, Mode::holding, Mode::holding, Mode::holding},
     {"hold_commanded", "hold_commanded", "hold_commanded", "hold_commanded"}},
    {Event::give_way, {Mode::holding, Mode::holding, Mode::holding, Mode::holding}, {"give_way", "give_way", "give_way", "give_way"}},
    {Event::separation,
     {Mode::holding, Mode::holding, Mode::holding, Mode::holding},
     {"keep_separation", "keep_separation", "keep_separation", "keep_separation"}},
    {Event::popup_near,
     {Mode::avoiding, Mode::avoiding, Mode::avoiding, Mode::avoiding},
     {"start_avoiding", "start_avoiding", "avoid", "resume_avoiding"}},
    {Event::clear,
     {Mode::following, Mode::following, Mode::following, Mode::following},
     {"start_following", "follow", "end_avoiding", "resume_following"}},
};

// Whether an event's own guard holds (the list of state_machine.hpp, one line each).
bool holds(Event e, const Guards& g) {
  switch (e) {
    case Event::abort: return g.abort;
    case Event::state_stale: return !g.has_state || (g.state_valid && !g.state_fresh);
    case Event::state_invalid: return g.has_state && !g.state_valid;
    case Event::no_path_yet: return !g.has_path;
    case Event::goal_reached: return g.arrived;
    case Event::replan_pending: return g.awaiting_path;
    case Event::dead_end: return g.dead_end;
    case Event::threats_unknown: return g.threats_unknown;
    case Event::hold_commanded: return g.hold_commanded;
    case Event::give_way: return g.giving_way;
    case Event::separation: return g.separation;
    case Event::popup_near: return g.popup_near;
    case Event::clear: return true;
  }
  return false;
}

}  // namespace

TEST_CASE("The transition table: every mode x event, its target mode and name", "[executive][state_machine]") {
  const TransitionTable& table = transition_table();
  for (const Row& r : kExpected) {
    for (int m = 0; m < 4; ++m) {
      const Transition& t = transition(kModes[m], r.event);
      INFO(to_string(kModes[m]) << " x " << to_string(r.event));
      CHECK(t.from == kModes[m]);
      CHECK(t.event == r.event);
      CHECK(t.to == r.to[m]);
      CHECK(std::string(t.name) == r.name[m]);
      CHECK(&table[static_cast<std::size_t>(m)][static_cast<std::size_t>(r.event)] == &t);
    }
  }
  for (Mode m : {Mode::arrived, Mode::aborted}) {
    for (Event e : kEvents) {
      const Transition& t = transition(m, e);
      INFO(to_string(m) << " x " << to_string(e));
      CHECK(t.to == m);
      CHECK(std::string(t.name) == "ended");
    }
  }
  // Every event has its row, and to_string names each mode and event once.
  CHECK(std::size(kExpected) == static_cast<std::size_t>(kEventCount));
  std::set<std::string> names;
  for (Event e : kEvents) names.insert(to_string(e));
  for (Mode m : kModes) names.insert(to_string(m));
  CHECK(names.size() == static_cast<std::size_t>(kEventCount + kModeCount));
  CHECK(std::size(kEvents) == static_cast<std::size_t>(kEventCount));
}

TEST_CASE("classify: every combination of the 13 guards gives the first event whose guard holds", "[executive][state_machine]") {
  constexpr int kGuards = 13;
  for (int bits = 0; bits < (1 << kGuards); ++bits) {
    const auto bit = [bits](int i) { return ((bits >> i) & 1) != 0; };
    Guards g;
    g.abort = bit(0);
    g.has_state = bit(1);
    g.state_valid = bit(2);
    g.state_fresh = bit(3);
    g.has_path = bit(4);
    g.arrived = bit(5);
    g.awaiting_path = bit(6);
    g.dead_end = bit(7);
    g.threats_unknown = bit(8);
    g.hold_commanded = bit(9);
    g.giving_way = bit(10);
    g.separation = bit(11);
    g.popup_near = bit(12);
    const Event got = classify(g);
    INFO("guards " << bits << " -> " << to_string(got));
    REQUIRE(holds(got, g));
    for (Event e : kEvents) {
      if (e == got) break;
      REQUIRE_FALSE(holds(e, g));
    }
  }
}

namespace {

// 12 x 12 open hex map, 1 km cells; the path east along row 2, then up.
struct World {
  Map map{Grid(Layout::hex, 12, 12, 1000.0)};
  std::vector<Vec2> path;
  Vec2 start;
  World() {
    const Grid& g = map.grid();
    path = {g.center({2, 1}), g.center({2, 5}), g.center({8, 8})};
    start = path[0];
  }
};

ExecutiveInputs at(double t, Vec2 p) {
  ExecutiveInputs in;
  in.now_s = t;
  in.has_state = true;
  in.state.position_m = p;
  in.state.heading_rad = 0.0;  // east, toward key node 1
  in.state.v_mps = 30.0;
  in.state_stamp_s = t;
  return in;
}

constexpr std::int32_t kNearPopup = 101;  // within avoid_range_m of the start, off the path
constexpr std::int32_t kNodePopup = 100;  // on key node 1

// One executive of vehicle 2 (a fleet of separation 150 m, vehicle 1 has right of way), brought
// into a mode by the steps that lead there; t is the time of its latest step.
struct Drive {
  World w;
  Executive e{w.map, ExecutiveConfig{}};
  double t = 0.0;
  std::vector<OtherVehicle> sky;

  Drive(Mode start, Event next) {
    e.set_fleet(2, 150.0);
    const bool pathless = next == Event::no_path_yet;
    if (next == Event::goal_reached) w.path.pop_back();  // key node 1 the last: arrival there
    switch (start) {
      case Mode::idle:
        if (!pathless) REQUIRE(e.set_path(w.path).ok());
        return;
      case Mode::following:
      case Mode::avoiding:
      case Mode::holding:
        REQUIRE(e.set_path(w.path).ok());
        if (start == Mode::avoiding) REQUIRE(e.report_popup(kNearPopup, w.start + Vec2{0.0, 400.0}, 100.0));
        step(at(t, w.start));
        if (start == Mode::holding) {
          if (next == Event::give_way) {
            fire(Event::give_way);  // holding while giving way; the next step gives way still
          } else {
            ExecutiveInputs blind = at(t += 0.1, w.start);
            blind.has_state = false;  // holding blind
            step(blind);
          }
        }
        return;
      case Mode::arrived:
        REQUIRE(e.set_path(std::vector<Vec2>{w.start, w.start + Vec2{100.0, 0.0}}).ok());
        step(at(t, w.start));
        return;
      case Mode::aborted:
        if (!pathless) REQUIRE(e.set_path(w.path).ok());
        ExecutiveInputs abort = at(t, w.start);
        abort.abort = true;  // (an accepted ABORT command would be sensed in every later step)
        step(abort);
        return;
    }
  }

  const ExecutiveOutput& step(const ExecutiveInputs& in) { return e.step(in); }

  // The next step, arranged so that `ev` is the event its guards give.
  const ExecutiveOutput& fire(Event ev) {
    ExecutiveInputs in = at(t += 0.1, w.start);
    switch (ev) {
      case Event::abort: in.abort = true; break;
      case Event::state_stale: in.state_stamp_s = t - 1.0; break;
      case Event::state_invalid: in.state.v_mps = std::nan(""); break;
      case Event::no_path_yet: break;
      case Event::goal_reached: in.state.position_m = w.path.back(); break;
      case Event::replan_pending: REQUIRE(e.report_popup(kNodePopup, w.path[1], 300.0)); break;
      case Event::dead_end: e.path_unavailable(); break;
      case Event::threats_unknown: in.threats_unknown = true; break;
      case Event::hold_commanded: REQUIRE(e.command(FlightCommandKind::hold).ok()); break;
      case Event::give_way:
        // A standoff: no approach for longer than give_way_after_s, vehicle 1 ahead within 2 separations.
        in = at(t += 5.0, w.start);
        sky = {{1, at(t, w.start + Vec2{250.0, 0.0}).state, t}};
        sky[0].state.heading_rad = std::acos(-1.0);
        in.others = sky;
        break;
      case Event::separation:
        // Vehicle 1 well inside the separation, head-on: no command keeps it.
        sky = {{1, at(t, w.start + Vec2{40.0, 0.0}).state, t}};
        sky[0].state.heading_rad = std::acos(-1.0);
        in.others = sky;
        break;
      case Event::popup_near: REQUIRE(e.report_popup(kNearPopup, w.start + Vec2{0.0, 400.0}, 100.0)); break;
      case Event::clear: e.withdraw_popup(kNearPopup); break;
    }
    return step(in);
  }
};

// Whether the executive meets event ev in mode m. A step of an ended flight senses only its
// inputs and the path (it acts on nothing, so it runs no bookkeeping and no IDWA); the path is
// never taken away; and an executive that just got its path, or comes back from a blind spell,
// starts its sub-path's timers, so no standoff is seen in that step.
bool met(Mode m, Event ev) {
  if (terminal(m)) {
    return ev == Event::abort || ev == Event::state_stale || ev == Event::state_invalid || ev == Event::clear ||
           (m == Mode::aborted && ev == Event::no_path_yet);
  }
  if (ev == Event::no_path_yet) return m == Mode::idle;
  if (ev == Event::give_way) return m != Mode::idle;
  return true;
}

}  // namespace

TEST_CASE("Executive::step takes the table's transition for every mode x event it can meet", "[executive][state_machine]") {
  int driven = 0;
  for (Mode m : kModes) {
    for (Event ev : kEvents) {
      if (!met(m, ev)) continue;
      INFO(to_string(m) << " x " << to_string(ev));
      Drive d(m, ev);
      REQUIRE(d.e.last().mode == m);
      const ExecutiveOutput& o = d.fire(ev);
      const Transition& t = transition(m, ev);
      CHECK(o.event == ev);
      CHECK(std::string(o.transition) == t.name);
      CHECK(o.mode == t.to);
      ++driven;
    }
  }
  // 4 modes x 12 events (no_path_yet only while idle, giving way never in the step a path
  // starts), and the ended flights' 4 + 5.
  CHECK(driven == 4 * 12 - 1 + 1 + 4 + 5);
}

TEST_CASE("The transition's action: a held mode names its reason, the flight's counters count the events", "[executive][state_machine]") {
  {
    Drive d(Mode::following, Event::state_stale);
    const ExecutiveOutput& o = d.fire(Event::state_stale);
    CHECK(o.reason == Reason::state_stale);
    CHECK(d.e.counters().stale_ticks == 1);
    CHECK_FALSE(o.idwa_ran);
  }
  {
    Drive d(Mode::following, Event::replan_pending);
    const ExecutiveOutput& o = d.fire(Event::replan_pending);
    CHECK(o.reason == Reason::replan_pending);
    CHECK(o.replan_requested);
    CHECK(d.e.replan_request().reason == Reason::key_node_covered);
  }
  {
    Drive d(Mode::following, Event::give_way);
    const ExecutiveOutput& o = d.fire(Event::give_way);
    CHECK(o.reason == Reason::give_way);
    CHECK(d.e.counters().give_ways == 1);
    CHECK(o.idwa_ran);  // backing off is IDWA's command
  }
  {
    Drive d(Mode::following, Event::separation);
    const ExecutiveOutput& o = d.fire(Event::separation);
    CHECK(o.reason == Reason::separation);
    CHECK(d.e.idwa().last().separation_hold);
  }
  {
    // An ended flight counts no stale tick: it senses, it does not act.
    Drive d(Mode::arrived, Event::state_stale);
    const ExecutiveOutput& o = d.fire(Event::state_stale);
    CHECK(o.mode == Mode::arrived);
    CHECK(o.reason == Reason::none);
    CHECK(d.e.counters().stale_ticks == 0);
  }
}
