#include "hexnav/executive/executive.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

namespace hexnav::executive {

namespace {
bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
}  // namespace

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
  }
  return "?";
}

std::optional<std::string> ExecutiveConfig::validate() const {
  if (auto e = limits.validate()) return e;
  if (auto e = idwa.validate()) return e;
  const auto fin = [](double v) { return std::isfinite(v); };
  const auto bad = [](const char* f, const char* rule) { return std::string(f) + ": " + rule; };
  if (!fin(acceptance_radius_m) || acceptance_radius_m <= 0) return bad("acceptance_radius_m", "must be a finite number > 0");
  if (!fin(state_timeout_s) || state_timeout_s < idwa.control_period_s) return bad("state_timeout_s", "must be finite and at least control_period_s");
  if (!fin(avoid_range_m) || avoid_range_m < 0) return bad("avoid_range_m", "must be a finite number >= 0");
  if (!fin(block_timeout_s) || block_timeout_s <= 0) return bad("block_timeout_s", "must be a finite number > 0");
  if (!fin(progress_m) || progress_m <= 0) return bad("progress_m", "must be a finite number > 0");
  if (!fin(stall_speed_mps) || stall_speed_mps < 0) return bad("stall_speed_mps", "must be a finite number >= 0");
  if (!fin(stall_timeout_s) || stall_timeout_s <= 0) return bad("stall_timeout_s", "must be a finite number > 0");
  if (max_replans < 0 || max_replans > 1000) return bad("max_replans", "must be in [0, 1000]");
  if (max_key_nodes < 2 || max_key_nodes > (1 << 24)) return bad("max_key_nodes", "must be in [2, 2^24]");
  if (popup_capacity < 1 || popup_capacity > 4096) return bad("popup_capacity", "must be in [1, 4096]");
  // The window's samples are preallocated: keep their number sane.
  const double nv = (limits.accel_mps2 + limits.decel_mps2) * idwa.control_period_s / idwa.speed_resolution_mps + 2;
  const double nw = 2.0 * limits.alpha_max_radps2 * idwa.control_period_s / idwa.omega_resolution_radps + 2;
  if (nv * nw > 20000) return bad("speed_resolution_mps", "with omega_resolution_degps, the window would hold more than 20000 candidates");
  return std::nullopt;
}

namespace {

struct Param {
  const char* name;
  std::function<void(ExecutiveConfig&, double)> set;
  bool integer = false;
};

const std::vector<Param>& params() {
  static const std::vector<Param> p{
      {"v_min_mps", [](ExecutiveConfig& c, double v) { c.limits.v_min_mps = v; }},
      {"v_max_mps", [](ExecutiveConfig& c, double v) { c.limits.v_max_mps = v; }},
      {"omega_max_degps", [](ExecutiveConfig& c, double v) { c.limits.omega_max_radps = deg_to_rad(v); }},
      {"accel_mps2", [](ExecutiveConfig& c, double v) { c.limits.accel_mps2 = v; }},
      {"decel_mps2", [](ExecutiveConfig& c, double v) { c.limits.decel_mps2 = v; }},
      {"alpha_max_degps2", [](ExecutiveConfig& c, double v) { c.limits.alpha_max_radps2 = deg_to_rad(v); }},
      {"heading_weight", [](ExecutiveConfig& c, double v) { c.idwa.heading_weight = v; }},
      {"clearance_weight", [](ExecutiveConfig& c, double v) { c.idwa.clearance_weight = v; }},
      {"speed_weight", [](ExecutiveConfig& c, double v) { c.idwa.speed_weight = v; }},
      {"predict_dt_s", [](ExecutiveConfig& c, double v) { c.idwa.predict_dt_s = v; }},
      {"predict_steps", [](ExecutiveConfig& c, double v) { c.idwa.predict_steps = static_cast<int>(v); }, true},
      {"control_period_s", [](ExecutiveConfig& c, double v) { c.idwa.control_period_s = v; }},
      {"speed_resolution_mps", [](ExecutiveConfig& c, double v) { c.idwa.speed_resolution_mps = v; }},
      {"omega_resolution_degps", [](ExecutiveConfig& c, double v) { c.idwa.omega_resolution_radps = deg_to_rad(v); }},
      {"safety_radius_m", [](ExecutiveConfig& c, double v) { c.idwa.safety_radius_m = v; }},
      {"clearance_cap_m", [](ExecutiveConfig& c, double v) { c.idwa.clearance_cap_m = v; }},
      {"sweep_steps", [](ExecutiveConfig& c, double v) { c.idwa.sweep_steps = static_cast<int>(v); }, true},
      {"acceptance_radius_m", [](ExecutiveConfig& c, double v) { c.acceptance_radius_m = v; }},
      {"state_timeout_s", [](ExecutiveConfig& c, double v) { c.state_timeout_s = v; }},
      {"avoid_range_m", [](ExecutiveConfig& c, double v) { c.avoid_range_m = v; }},
      {"block_timeout_s", [](ExecutiveConfig& c, double v) { c.block_timeout_s = v; }},
      {"progress_m", [](ExecutiveConfig& c, double v) { c.progress_m = v; }},
      {"stall_speed_mps", [](ExecutiveConfig& c, double v) { c.stall_speed_mps = v; }},
      {"stall_timeout_s", [](ExecutiveConfig& c, double v) { c.stall_timeout_s = v; }},
      {"max_replans", [](ExecutiveConfig& c, double v) { c.max_replans = static_cast<int>(v); }, true},
  };
  return p;
}

// The validate() message names its field first ("field: ..."); the override that set it
// (if any) gives the line.
int line_of(const std::vector<UavOverride>& overrides, const std::string& message) {
  const std::string field = message.substr(0, message.find(':'));
  static const std::pair<const char*, const char*> renamed[] = {
      {"omega_max_radps", "omega_max_degps"}, {"alpha_max_radps2", "alpha_max_degps2"},
      {"omega_resolution_radps", "omega_resolution_degps"}};
  std::string key = field;
  for (const auto& [from, to] : renamed) {
    if (field == from) key = to;
  }
  for (const UavOverride& o : overrides) {
    if (o.key == key) return o.line;
  }
  return 0;
}

}  // namespace

Result<ExecutiveConfig> ExecutiveConfig::from_overrides(const std::vector<UavOverride>& overrides, std::string_view source) {
  ExecutiveConfig c;
  const auto where = [&](int line) { return std::string(source) + (line > 0 ? ":" + std::to_string(line) : ""); };
  for (const UavOverride& o : overrides) {
    const Param* found = nullptr;
    for (const Param& p : params()) {
      if (o.key == p.name) found = &p;
    }
    if (found == nullptr) {
      std::string names;
      for (const Param& p : params()) names += (names.empty() ? "" : ", ") + std::string(p.name);
      return Error{where(o.line), "unknown uav parameter '" + o.key + "' (known: " + names + ")"};
    }
    if (found->integer && (o.value != std::floor(o.value) || std::abs(o.value) > 1e9)) {
      return Error{where(o.line), "uav." + o.key + " must be a whole number, got " + std::to_string(o.value)};
    }
    found->set(c, o.value);
  }
  if (auto e = c.validate()) return Error{where(line_of(overrides, *e)), "uav." + *e};
  return c;
}

Executive::Executive(const Map& map, const ExecutiveConfig& config)
    : config_(config), field_(map, config.popup_capacity), idwa_(config.idwa, config.limits) {
  assert(!config.validate());
  path_.resize(static_cast<std::size_t>(config_.max_key_nodes));
  popups_.resize(static_cast<std::size_t>(config_.popup_capacity));
}

bool Executive::set_path(std::span<const Vec2> key_nodes_m, const char** why) {
  const char* problem = nullptr;
  if (key_nodes_m.empty()) {
    problem = "the path has no key nodes";
  } else if (key_nodes_m.size() > path_.size()) {
    problem = "the path has more key nodes than max_key_nodes";
  } else if (!std::all_of(key_nodes_m.begin(), key_nodes_m.end(), finite)) {
    problem = "a key node is not finite";
  }
  if (problem != nullptr) {
    ++counters_.rejected_paths;
    if (why != nullptr) *why = problem;
    return false;
  }
  std::copy(key_nodes_m.begin(), key_nodes_m.end(), path_.begin());
  path_len_ = static_cast<int>(key_nodes_m.size());
  // Key node 0 is where the path starts: the vehicle is there (take-off, or the cell it
  // asked to replan from).
  target_ = path_len_ > 1 ? 1 : 0;
  awaiting_path_ = false;
  if (reason_ == Reason::no_path || reason_ == Reason::replan_limit || reason_ == Reason::replan_pending) reason_ = Reason::none;
  subpath_started_ = false;
  return true;
}

void Executive::path_unavailable() {
  awaiting_path_ = false;
  reason_ = Reason::no_path;
}

bool Executive::report_popup(std::int32_t id, Vec2 center_m, double radius_m) {
  if (id < 0 || !finite(center_m) || !std::isfinite(radius_m) || radius_m <= 0.0 || radius_m > 1e6) {
    ++counters_.rejected_threats;
    return false;
  }
  int slot = -1;
  for (int i = 0; i < popup_count_; ++i) {
    if (popups_[i].id == id) slot = i;
  }
  if (slot < 0) {
    if (popup_count_ >= config_.popup_capacity) {
      ++counters_.rejected_threats;
      return false;
    }
    slot = popup_count_++;
  }
  popups_[slot] = {id, center_m, radius_m};
  field_.set_popup(slot, center_m, radius_m);
  return true;
}

void Executive::withdraw_popup(std::int32_t id) {
  for (int i = 0; i < popup_count_; ++i) {
    if (popups_[i].id != id) continue;
    const int last = popup_count_ - 1;
    if (i != last) {
      popups_[i] = popups_[last];
      field_.set_popup(i, popups_[i].center_m, popups_[i].radius_m);
    }
    field_.remove_popup(last);
    --popup_count_;
    return;
  }
}

bool Executive::state_valid(const ExecutiveInputs& in) const {
  const VehicleState& s = in.state;
  if (!finite(s.position_m) || !std::isfinite(s.heading_rad) || !std::isfinite(s.v_mps) ||
      !std::isfinite(s.omega_radps) || !std::isfinite(in.state_stamp_s)) {
    return false;
  }
  const VehicleLimits& l = config_.limits;
  if (s.v_mps < -0.5 || s.v_mps > 1.5 * l.v_max_mps + 1.0) return false;
  if (std::abs(s.omega_radps) > 2.0 * l.omega_max_radps) return false;
  if (std::abs(s.heading_rad) > 4.0 * 3.14159265358979) return false;
  // Outside the flight area is a violation the executive must still fly out of; farther
  // than the area's own size from it is a broken estimate.
  const Grid& g = field_.grid();
  const Vec2 lo = g.min_corner_m();
  const Vec2 hi = g.max_corner_m();
  const double slack = std::max(hi.x - lo.x, hi.y - lo.y);
  if (s.position_m.x < lo.x - slack || s.position_m.x > hi.x + slack || s.position_m.y < lo.y - slack ||
      s.position_m.y > hi.y + slack) {
    return false;
  }
  // A stamp from the future (beyond one period of clock skew) is as bad as none.
  return in.state_stamp_s <= in.now_s + config_.idwa.control_period_s;
}

void Executive::stop_command(double dt_s) {
  // From the last command (the vehicle is taken to have followed it): its window's lowest
  // speed, and the turn rate closest to straight.
  VehicleState was;
  was.v_mps = last_cmd_.v_mps;
  was.omega_radps = last_cmd_.omega_radps;
  const DynamicWindow w = dynamic_window(config_.limits, was, dt_s);
  last_cmd_ = {w.v_lo, std::clamp(0.0, w.omega_lo, w.omega_hi)};
  out_.command = last_cmd_;
}

void Executive::hold(const ExecutiveInputs& in, bool state_ok) {
  out_.mode = Mode::holding;
  if (!state_ok) {
    // Blind: brake and stop turning, open loop, from the last command.
    have_hold_point_ = false;
    stop_command(config_.idwa.control_period_s);
    return;
  }
  if (!have_hold_point_) {
    hold_point_ = in.state.position_m;
    have_hold_point_ = true;
  }
  // Brake to v_min while IDWA keeps the turn safe; a fixed-wing (v_min > 0) loiters back
  // toward the hold point.
  fly_to(in.state, hold_point_, config_.limits.v_min_mps);
}

void Executive::fly_to(const VehicleState& s, Vec2 goal, double v_cap_mps) {
  const IdwaDecision& d = idwa_.step(s, goal, field_, v_cap_mps);
  out_.idwa_ran = true;
  out_.idwa = d.stats;
  out_.clearance_m = d.nearest.distance_m;
  out_.nearest_kind = d.nearest.kind;
  out_.local_goal_m = goal;
  last_cmd_ = d.command;
  out_.command = d.command;
}

void Executive::start_subpath(double now_s, Vec2 position_m) {
  best_dist_ = distance(position_m, path_[target_]);
  best_time_ = now_s;
  subpath_started_ = true;
  stall_since_ = now_s;
  stall_anchor_ = position_m;
}

void Executive::request_replan(Reason why, const ExecutiveInputs& in) {
  if (replans_ >= config_.max_replans) {
    reason_ = Reason::replan_limit;
    return;
  }
  ++replans_;
  ++counters_.replans_requested;
  request_.id += 1;
  request_.reason = why;
  request_.from_m = in.state.position_m;
  request_.time_s = in.now_s;
  out_.replan_requested = true;
  awaiting_path_ = true;
  reason_ = Reason::replan_pending;
}

const ExecutiveOutput& Executive::step(const ExecutiveInputs& in) {
  ++counters_.ticks;
  const double dt = config_.idwa.control_period_s;
  out_.replan_requested = false;
  out_.idwa_ran = false;
  out_.idwa = {};
  out_.subpath = subpath_;
  out_.key_node = target_;
  if (mode_ == Mode::arrived || mode_ == Mode::aborted) {
    stop_command(dt);
    out_.mode = mode_;
    return out_;
  }
  if (in.abort) {
    mode_ = Mode::aborted;
    reason_ = Reason::abort_requested;
    out_.mode = mode_;
    out_.reason = reason_;
    stop_command(dt);
    return out_;
  }

  const bool fresh = in.has_state && std::isfinite(in.state_stamp_s) && in.now_s - in.state_stamp_s <= config_.state_timeout_s;
  const bool valid = in.has_state && state_valid(in);
  if (!in.has_state || (valid && !fresh)) {
    ++counters_.stale_ticks;
    out_.reason = Reason::state_stale;
  } else if (!valid) {
    ++counters_.invalid_states;
    out_.reason = Reason::state_invalid;
  }
  if (!(fresh && valid)) {
    if (mode_ == Mode::idle) {
      out_.mode = Mode::idle;
      stop_command(dt);
    } else {
      mode_ = Mode::holding;
      blind_ = true;
      hold(in, false);
    }
    return out_;
  }
  const Vec2 p = in.state.position_m;

  if (path_len_ == 0) {
    mode_ = Mode::idle;
    out_.reason = Reason::none;
    hold(in, true);
    out_.mode = Mode::idle;
    return out_;
  }

  if (!awaiting_path_ && reason_ != Reason::no_path && reason_ != Reason::replan_limit) {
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
      ++subpath_;
      ++counters_.key_nodes_reached;
      mode_ = Mode::arrived;
      reason_ = Reason::none;
      out_.mode = mode_;
      out_.reason = reason_;
      out_.subpath = subpath_;
      out_.local_goal_m = path_[target_];
      stop_command(dt);
      return out_;
    }
    // Beyond the paper: a pop-up on the next key node, or a sub-path that makes no progress
    // for long, asks for a new global path from here.
    const Vec2 node = path_[target_];
    for (int i = 0; i < popup_count_; ++i) {
      if (distance(node, popups_[i].center_m) < popups_[i].radius_m + config_.idwa.safety_radius_m) {
        request_replan(Reason::key_node_covered, in);
        break;
      }
    }
    if (distance(p, stall_anchor_) > config_.stall_speed_mps * config_.stall_timeout_s) {
      stall_anchor_ = p;
      stall_since_ = in.now_s;
    }
    const bool stalled = in.now_s - stall_since_ > config_.stall_timeout_s;
    if (!awaiting_path_ && reason_ != Reason::replan_limit && (in.now_s - best_time_ > config_.block_timeout_s || stalled)) {
      request_replan(Reason::subpath_blocked, in);
    }
  }
  out_.subpath = subpath_;
  out_.key_node = target_;
  if (awaiting_path_ || reason_ == Reason::no_path || reason_ == Reason::replan_limit) {
    mode_ = Mode::holding;
    out_.reason = reason_;
    hold(in, true);
    return out_;
  }

  have_hold_point_ = false;
  reason_ = Reason::none;
  out_.reason = Reason::none;
  const Vec2 goal = path_[target_];
  fly_to(in.state, goal, std::numeric_limits<double>::infinity());
  const double dist = distance(p, goal);
  if (dist < best_dist_ - config_.progress_m) {
    best_dist_ = dist;
    best_time_ = in.now_s;
  }
  bool near_popup = false;
  if (popup_count_ > 0 && config_.avoid_range_m > 0) {
    near_popup = field_.nearest(p, config_.avoid_range_m, kMaskPopups).kind == ThreatKind::popup;
  }
  mode_ = near_popup ? Mode::avoiding : Mode::following;
  out_.mode = mode_;
  return out_;
}

}  // namespace hexnav::executive
