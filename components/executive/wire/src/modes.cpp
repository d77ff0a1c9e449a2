#include "hexnav/executive/wire/modes.hpp"

namespace hexnav::executive::adapter {

hexnav_msg_ExecMode to_msg(Mode m) {
  switch (m) {
    case Mode::idle: return hexnav_msg_MODE_IDLE;
    case Mode::following: return hexnav_msg_MODE_FOLLOWING;
    case Mode::avoiding: return hexnav_msg_MODE_AVOIDING;
    case Mode::holding: return hexnav_msg_MODE_HOLDING;
    case Mode::arrived: return hexnav_msg_MODE_ARRIVED;
    case Mode::aborted: return hexnav_msg_MODE_ABORTED;
  }
  return hexnav_msg_MODE_IDLE;
}

std::optional<Mode> from_msg(hexnav_msg_ExecMode m) {
  switch (m) {
    case hexnav_msg_MODE_IDLE: return Mode::idle;
    case hexnav_msg_MODE_FOLLOWING: return Mode::following;
    case hexnav_msg_MODE_AVOIDING: return Mode::avoiding;
    case hexnav_msg_MODE_HOLDING: return Mode::holding;
    case hexnav_msg_MODE_ARRIVED: return Mode::arrived;
    case hexnav_msg_MODE_ABORTED: return Mode::aborted;
  }
  return std::nullopt;
}

hexnav_msg_HoldReason to_msg(Reason r) {
  switch (r) {
    case Reason::none: return hexnav_msg_HOLD_NONE;
    case Reason::state_stale: return hexnav_msg_HOLD_STATE_STALE;
    case Reason::state_invalid: return hexnav_msg_HOLD_STATE_INVALID;
    case Reason::replan_pending: return hexnav_msg_HOLD_REPLAN_PENDING;
    case Reason::no_path: return hexnav_msg_HOLD_NO_PATH;
    case Reason::replan_limit: return hexnav_msg_HOLD_REPLAN_LIMIT;
    case Reason::key_node_covered: return hexnav_msg_HOLD_KEY_NODE_COVERED;
    case Reason::subpath_blocked: return hexnav_msg_HOLD_SUBPATH_BLOCKED;
    case Reason::abort_requested: return hexnav_msg_HOLD_ABORT_REQUESTED;
    case Reason::replan_unanswered: return hexnav_msg_HOLD_REPLAN_UNANSWERED;
    case Reason::hold_commanded: return hexnav_msg_HOLD_COMMANDED;
    case Reason::new_goal: return hexnav_msg_HOLD_NEW_GOAL;
    case Reason::separation: return hexnav_msg_HOLD_SEPARATION;
    case Reason::threats_unknown: return hexnav_msg_HOLD_THREATS_UNKNOWN;
    case Reason::give_way: return hexnav_msg_HOLD_GIVE_WAY;
  }
  return hexnav_msg_HOLD_NONE;
}

std::optional<Reason> from_msg(hexnav_msg_HoldReason r) {
  switch (r) {
    case hexnav_msg_HOLD_NONE: return Reason::none;
    case hexnav_msg_HOLD_STATE_STALE: return Reason::state_stale;
    case hexnav_msg_HOLD_STATE_INVALID: return Reason::state_invalid;
    case hexnav_msg_HOLD_REPLAN_PENDING: return Reason::replan_pending;
    case hexnav_msg_HOLD_NO_PATH: return Reason::no_path;
    case hexnav_msg_HOLD_REPLAN_LIMIT: return Reason::replan_limit;
    case hexnav_msg_HOLD_KEY_NODE_COVERED: return Reason::key_node_covered;
    case hexnav_msg_HOLD_SUBPATH_BLOCKED: return Reason::subpath_blocked;
    case hexnav_msg_HOLD_ABORT_REQUESTED: return Reason::abort_requested;
    case hexnav_msg_HOLD_REPLAN_UNANSWERED: return Reason::replan_unanswered;
    case hexnav_msg_HOLD_COMMANDED: return Reason::hold_commanded;
    case hexnav_msg_HOLD_NEW_GOAL: return Reason::new_goal;
    case hexnav_msg_HOLD_SEPARATION: return Reason::separation;
    case hexnav_msg_HOLD_THREATS_UNKNOWN: return Reason::threats_unknown;
    case hexnav_msg_HOLD_GIVE_WAY: return Reason::give_way;
  }
  return std::nullopt;
}

std::optional<hexnav_msg_ReplanReason> to_replan_msg(Reason r) {
  if (r == Reason::key_node_covered) return hexnav_msg_REPLAN_KEY_NODE_COVERED;
  if (r == Reason::subpath_blocked) return hexnav_msg_REPLAN_SUBPATH_BLOCKED;
  if (r == Reason::new_goal) return hexnav_msg_REPLAN_NEW_GOAL;
  return std::nullopt;
}

std::optional<Reason> from_msg(hexnav_msg_ReplanReason r) {
  switch (r) {
    case hexnav_msg_REPLAN_KEY_NODE_COVERED: return Reason::key_node_covered;
    case hexnav_msg_REPLAN_SUBPATH_BLOCKED: return Reason::subpath_blocked;
    case hexnav_msg_REPLAN_NEW_GOAL: return Reason::new_goal;
  }
  return std::nullopt;
}

}  // namespace hexnav::executive::adapter
