// Executive::step, the state machine (state_machine.hpp, docs/executive.md#modes): sensing the
// guards, the bookkeeping they depend on, and the transitions' actions. The rest of the
// Executive (paths, commands, threat reports, holding and flying, fleets) is executive.cpp.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hexnav/executive/executive.hpp"

namespace hexnav::executive {

void Executive::sense_state(const ExecutiveInputs& in, Guards& g, StateFault& fault) const {
  g.abort = in.abort || abort_commanded_;
  g.has_state = in.has_state;
  g.state_fresh = in.has_state && std::isfinite(in.state_stamp_s) && in.now_s - in.state_stamp_s <= config_.state_timeout_s;
  fault = in.has_state ? state_fault(in) : StateFault{};
  g.state_valid = in.has_state && !fault;
  g.has_path = path_len_ > 0;
}

void Executive::advance(const ExecutiveInputs& in, Guards& g) {
  const Vec2 p = in.state.position_m;
  if (resume_pending_) {
    resume_pending_ = false;
    target_ = resume_key_node(path(), p, config_.acceptance_radius_m);
    subpath_ = std::max(subpath_, target_ - 1);
  }
  if (awaiting_path_ && in.now_s - request_.time_s > config_.replan_timeout_s) {
    // Replans always end: asked again a few times, then a stated hold.
    if (request_.retry < config_.replan_retries) {
      const int retry = request_.retry + 1;
      ++counters_.replan_retries;
      ask(request_.reason, p, in.now_s);
      request_.retry = retry;
    } else {
      awaiting_path_ = false;
      reason_ = Reason::replan_unanswered;
      ++counters_.replans_unanswered;
    }
  }
  if (reask_ && !awaiting_path_) {
    reask_ = false;
    reason_ = Reason::none;
    request_.retry = 0;
    ask(request_.reason, p, in.now_s);
  }
  if (pending_goal_) {
    pending_goal_ = false;
    request_replan(Reason::new_goal, in);
  }
  if (in.threats_unknown) subpath_started_ = false;  // time on hold is not time without progress
  if (!awaiting_path_ && !dead_end() && !hold_commanded_ && !in.threats_unknown) {
    // After a blind spell the timers restart: time without a state is not time without progress.
    if (!subpath_started_ || blind_) start_subpath(in.now_s, p);
    blind_ = false;
    // Key-node sequencing: every key node inside the acceptance radius is reached.
    while (target_ < path_len_ - 1 && distance(p, path_[target_]) <= config_.acceptance_radius_m) {
      ++target_;
      ++subpath_;
      ++counters_.key_nodes_reached;
      start_subpath(in.now_s, p);
    }
    if (target_ == path_len_ - 1 && distance(p, path_[target_]) <= config_.acceptance_radius_m) {
      g.arrived = true;
      return;
    }
    // Beyond the paper: a pop-up on the next key node, or a sub-path that makes no progress
    // for long, asks for a new global path from here.
    const Vec2 node = path_[target_];
    for (const KnownPopup& k : threats().known()) {
      if (distance(node, k.center_m) < k.radius_m + config_.idwa.safety_radius_m) {
        request_replan(Reason::key_node_covered, in);
        break;
      }
    }
    if (distance(p, stall_anchor_) > config_.stall_speed_mps * config_.stall_timeout_s) {
      stall_anchor_ = p;
      stall_since_ = in.now_s;
    }
    const bool stalled = in.now_s - stall_since_ > config_.stall_timeout_s;
    if (!awaiting_path_ && !dead_end() && !giving_way_ && (in.now_s - best_time_ > config_.block_timeout_s || stalled)) {
      request_replan(Reason::subpath_blocked, in);
    }
  }
  out_.subpath = subpath_;
  out_.key_node = target_;
  g.awaiting_path = awaiting_path_;
  g.dead_end = dead_end();
  g.threats_unknown = in.threats_unknown;
  g.hold_commanded = hold_commanded_;
}

void Executive::fly_on(const ExecutiveInputs& in, Guards& g) {
  const Vec2 p = in.state.position_m;
  have_hold_point_ = false;
  reason_ = Reason::none;
  out_.reason = Reason::none;
  const Vec2 goal = path_[target_];
  fly_to(in.state, goal, path_[path_len_ - 1], std::numeric_limits<double>::infinity());
  const double dist = distance(p, goal);
  if (dist < best_dist_ - config_.progress_m) {
    best_dist_ = dist;
    best_time_ = in.now_s;
  }
  g.separation = idwa_.last().separation_hold;
  if (threats().size() > 0 && config_.avoid_range_m > 0) {
    g.popup_near = field_.nearest(p, config_.avoid_range_m, kMaskPopups).kind == ThreatKind::popup;
  }
}

void Executive::act(const Transition& t, const ExecutiveInputs& in, const StateFault& fault) {
  const double dt = config_.idwa.control_period_s;
  if (terminal(t.from)) {
    stop_command(dt);
    return;
  }
  switch (t.event) {
    case Event::abort:
      reason_ = Reason::abort_requested;
      out_.reason = reason_;
      stop_command(dt);
      return;
    case Event::state_stale:
    case Event::state_invalid:
      if (t.event == Event::state_stale) {
        ++counters_.stale_ticks;
        out_.reason = Reason::state_stale;
      } else {
        ++counters_.invalid_states;
        last_state_fault_ = fault;
        out_.reason = Reason::state_invalid;
      }
      if (t.to == Mode::idle) {
        stop_command(dt);
      } else {
        blind_ = true;
        hold(in, false);  // blind: brake and stop turning, open loop
      }
      return;
    case Event::no_path_yet:
      out_.reason = Reason::none;
      hold(in, true);
      return;
    case Event::goal_reached:
      ++subpath_;
      ++counters_.key_nodes_reached;
      reason_ = Reason::none;
      out_.reason = reason_;
      out_.subpath = subpath_;
      out_.local_goal_m = path_[target_];
      stop_command(dt);
      return;
    case Event::replan_pending:
    case Event::dead_end:
      out_.reason = reason_;
      hold(in, true);
      return;
    case Event::threats_unknown:
      out_.reason = Reason::threats_unknown;
      hold(in, true);
      return;
    case Event::hold_commanded:
      out_.reason = Reason::hold_commanded;
      hold(in, true);
      return;
    case Event::give_way:
      back_off(in);
      return;
    case Event::separation:
      // Fleets: nothing safe keeps the separation; IDWA brakes and turns away (a stated hold).
      out_.reason = Reason::separation;
      return;
    case Event::popup_near:
    case Event::clear:
      return;  // fly_on() made the command
  }
}

const ExecutiveOutput& Executive::step(const ExecutiveInputs& in) {
  ++counters_.ticks;
  out_.replan_requested = false;
  out_.idwa_ran = false;
  out_.idwa = {};
  out_.subpath = subpath_;
  out_.key_node = target_;
  // Sense the guards in their order, acting only where a later guard depends on it: the
  // bookkeeping (replan requests, sequencing) runs with a usable state and a path, giving way is
  // decided before flying, and IDWA's verdict comes with the flying command. An ended flight
  // senses nothing it would have to act on.
  Guards g;
  StateFault fault;
  sense_state(in, g, fault);
  if (!terminal(mode_) && !g.abort && g.has_state && g.state_valid && g.state_fresh) {
    if (!in.others.empty() || !idwa_.moving_disks().empty()) load_others(in);
    if (g.has_path) {
      advance(in, g);
      const bool holds = g.arrived || g.awaiting_path || g.dead_end || g.threats_unknown || g.hold_commanded;
      // Fleets: a standoff with a vehicle of right of way is resolved by giving way to it.
      if (!holds) g.giving_way = (disk_count_ > 0 || giving_way_) && give_way(in, path_[target_]);
      if (!holds && !g.giving_way) fly_on(in, g);
    }
  }
  const Transition& t = transition(mode_, classify(g));
  act(t, in, fault);
  mode_ = t.to;
  out_.mode = t.to;
  out_.event = t.event;
  out_.transition = t.name;
  return out_;
}

}  // namespace hexnav::executive
