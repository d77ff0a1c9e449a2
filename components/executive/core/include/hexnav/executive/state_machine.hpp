#pragma once

// The executive's state machine (docs/executive.md#modes): its modes, the events one step is
// decided by, and the transition table mode x event -> mode, each transition named. Pure values:
// Executive::step senses the guards, classify() makes them the tick's one event, transition()
// says where it leads; the step then performs that transition's action (executive.cpp).

#include <array>
#include <cstdint>

namespace hexnav::executive {

// The executive's modes (docs/executive.md#modes).
enum class Mode : std::uint8_t {
  idle,       // no global path yet
  following,  // flying the key nodes with IDWA
  avoiding,   // the same, with a known pop-up within avoid_range_m
  holding,    // keeping safe in place: stale/invalid state, waiting for or without a path
  arrived,    // within the acceptance radius of the goal (terminal)
  aborted,    // told to abort (terminal)
};
inline constexpr int kModeCount = 6;
const char* to_string(Mode mode);
constexpr bool terminal(Mode m) { return m == Mode::arrived || m == Mode::aborted; }

// Why the executive holds (or why it asked for a new path).
enum class Reason : std::uint8_t {
  none,
  state_stale,      // no vehicle state for longer than state_timeout_s
  state_invalid,    // the latest vehicle state has NaN/inf or out-of-range fields
  replan_pending,   // a new global path was requested and has not arrived
  no_path,          // the mission planner found no path to the goal from here
  replan_limit,     // max_replans reached
  key_node_covered, // (replan) a known pop-up covers the next key node
  subpath_blocked,  // (replan) no progress toward the key node for block_timeout_s, or stalled
  abort_requested,
  replan_unanswered, // no answer to a replan request after replan_retries retries (stated hold)
  hold_commanded,    // a ground station's HOLD (until its RESUME)
  new_goal,          // (replan) a ground station's NEW_GOAL
  separation,        // fleets: no safe way on keeps the separation from another vehicle (IDWA's fallback)
  threats_unknown,   // a threat was reported that could not be kept (the threat table is full): hold until it can
  give_way,          // fleets: a standoff with a vehicle of right of way (a lower id): this one backs away until it has passed
};
const char* to_string(Reason reason);

// What one step is decided by: exactly one event per step, the first of this list whose guard
// holds (classify()). The last three are IDWA's verdict on the flying command, so they are
// sensed after IDWA ran.
enum class Event : std::uint8_t {
  abort,            // ExecutiveInputs::abort, or an accepted ABORT command
  state_stale,      // no state, or a valid one older than state_timeout_s
  state_invalid,    // the state breaks the state rule, or its stamp is not finite or from the future
  no_path_yet,      // a usable state, but no path was ever given
  goal_reached,     // within acceptance_radius_m of the last key node
  replan_pending,   // a replan request is waiting for its answer
  dead_end,         // no path (the planner had none), the replan limit, or replans unanswered
  threats_unknown,  // ExecutiveInputs::threats_unknown: a threat its caller could not keep
  hold_commanded,   // a ground station's HOLD, until its RESUME
  give_way,         // fleets: a standoff with a vehicle of right of way
  separation,       // fleets: IDWA found no command that keeps the separation
  popup_near,       // a known pop-up within avoid_range_m
  clear,            // nothing of the above: fly on
};
inline constexpr int kEventCount = 13;
const char* to_string(Event event);

// The guards the event is decided from (Executive::step senses them each step, in this order;
// a guard it did not get to is false).
struct Guards {
  bool abort = false;
  bool has_state = false;
  bool state_valid = false;  // check_state() and the stamp check pass
  bool state_fresh = false;  // now - stamp <= state_timeout_s
  bool has_path = false;
  bool arrived = false;      // sequencing reached the last key node (not while holding)
  bool awaiting_path = false;
  bool dead_end = false;
  bool threats_unknown = false;
  bool hold_commanded = false;
  bool giving_way = false;
  bool separation = false;
  bool popup_near = false;
};
// The first event of the list whose guard holds. Pure.
Event classify(const Guards& g);

// One entry of the table. name says what the step does (docs/executive.md#the-transition-table).
struct Transition {
  Mode from = Mode::idle;
  Event event = Event::clear;
  Mode to = Mode::idle;
  const char* name = "";
};

// The transition table: total (every mode x every event), static storage.
const Transition& transition(Mode from, Event event);
using TransitionTable = std::array<std::array<Transition, kEventCount>, kModeCount>;
const TransitionTable& transition_table();

}  // namespace hexnav::executive
