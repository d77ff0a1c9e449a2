#include "hexnav/executive/state_machine.hpp"

namespace hexnav::executive {

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::idle: return "idle";
    case Mode::following: return "following";
    case Mode::avoiding: return "avoiding";
    case Mode::holding: return "holding";
    case Mode::arrived: return "arrived";
    case Mode::aborted: return "aborted";
  }
  return "?";
}

const char* to_string(Reason reason) {
  switch (reason) {
    case Reason::none: return "none";
    case Reason::state_stale: return "state_stale";
    case Reason::state_invalid: return "state_invalid";
    case Reason::replan_pending: return "replan_pending";
    case Reason::no_path: return "no_path";
    case Reason::replan_limit: return "replan_limit";
    case Reason::key_node_covered: return "key_node_covered";
    case Reason::subpath_blocked: return "subpath_blocked";
    case Reason::abort_requested: return "abort_requested";
    case Reason::replan_unanswered: return "replan_unanswered";
    case Reason::hold_commanded: return "hold_commanded";
    case Reason::new_goal: return "new_goal";
    case Reason::separation: return "separation";
    case Reason::threats_unknown: return "threats_unknown";
    case Reason::give_way: return "give_way";
  }
  return "?";
}

const char* to_string(Event event) {
  switch (event) {
    case Event::abort: return "abort";
    case Event::state_stale: return "state_stale";
    case Event::state_invalid: return "state_invalid";
    case Event::no_path_yet: return "no_path_yet";
    case Event::goal_reached: return "goal_reached";
    case Event::replan_pending: return "replan_pending";
    case Event::dead_end: return "dead_end";
    case Event::threats_unknown: return "threats_unknown";
    case Event::hold_commanded: return "hold_commanded";
    case Event::give_way: return "give_way";
    case Event::separation: return "separation";
    case Event::popup_near: return "popup_near";
    case Event::clear: return "clear";
  }
  return "?";
}

Event classify(const Guards& g) {
  if (g.abort) return Event::abort;
  if (!g.has_state || (g.state_valid && !g.state_fresh)) return Event::state_stale;
  if (!g.state_valid) return Event::state_invalid;
  if (!g.has_path) return Event::no_path_yet;
  if (g.arrived) return Event::goal_reached;
  if (g.awaiting_path) return Event::replan_pending;
  if (g.dead_end) return Event::dead_end;
  if (g.threats_unknown) return Event::threats_unknown;
  if (g.hold_commanded) return Event::hold_commanded;
  if (g.giving_way) return Event::give_way;
  if (g.separation) return Event::separation;
  if (g.popup_near) return Event::popup_near;
  return Event::clear;
}

namespace {

// Where an event leads from a mode that has not ended, and the transition's name. The mode the
// step starts in matters only for idle (blind while idle stays idle) and for the name of a
// return to flying; every other event leads to the same mode from anywhere.
constexpr Transition entry(Mode from, Event ev) {
  Transition t{from, ev, from, "ended"};
  if (terminal(from)) return t;  // arrived and aborted are terminal: every event keeps them
  const bool idle = from == Mode::idle;
  const auto to = [&t](Mode m, const char* name) {
    t.to = m;
    t.name = name;
    return t;
  };
  switch (ev) {
    case Event::abort: return to(Mode::aborted, "abort");
    case Event::state_stale:
    case Event::state_invalid: return idle ? to(Mode::idle, "wait_for_state") : to(Mode::holding, "brake_blind");
    case Event::no_path_yet: return to(Mode::idle, "wait_for_path");
    case Event::goal_reached: return to(Mode::arrived, "arrive");
    case Event::replan_pending: return to(Mode::holding, "hold_for_path");
    case Event::dead_end: return to(Mode::holding, "hold_dead_end");
    case Event::threats_unknown: return to(Mode::holding, "hold_threats_unknown");
    case Event::hold_commanded: return to(Mode::holding, "hold_commanded");
    case Event::give_way: return to(Mode::holding, "give_way");
    case Event::separation: return to(Mode::holding, "keep_separation");
    case Event::popup_near:
      switch (from) {
        case Mode::idle: return to(Mode::avoiding, "start_avoiding");
        case Mode::following: return to(Mode::avoiding, "start_avoiding");
        case Mode::holding: return to(Mode::avoiding, "resume_avoiding");
        default: return to(Mode::avoiding, "avoid");
      }
    case Event::clear:
      switch (from) {
        case Mode::idle: return to(Mode::following, "start_following");
        case Mode::avoiding: return to(Mode::following, "end_avoiding");
        case Mode::holding: return to(Mode::following, "resume_following");
        default: return to(Mode::following, "follow");
      }
  }
  return t;
}

constexpr TransitionTable make_table() {
  TransitionTable table{};
  for (int m = 0; m < kModeCount; ++m) {
    for (int e = 0; e < kEventCount; ++e) {
      table[static_cast<std::size_t>(m)][static_cast<std::size_t>(e)] = entry(static_cast<Mode>(m), static_cast<Event>(e));
    }
  }
  return table;
}

constexpr TransitionTable kTable = make_table();

}  // namespace

const Transition& transition(Mode from, Event event) {
  return kTable[static_cast<std::size_t>(from)][static_cast<std::size_t>(event)];
}

const TransitionTable& transition_table() { return kTable; }

}  // namespace hexnav::executive
