#include "hexnav/executive/executive.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

namespace hexnav::executive {

namespace {
bool finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
}  // namespace

const char* to_string(FlightCommandKind kind) {
  switch (kind) {
    case FlightCommandKind::abort: return "abort";
    case FlightCommandKind::hold: return "hold";
    case FlightCommandKind::resume: return "resume";
    case FlightCommandKind::new_goal: return "new_goal";
  }
  return "?";
}

namespace {
double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return distance(p, {a.x + u * dx, a.y + u * dy});
}
}  // namespace

int resume_key_node(std::span<const Vec2> nodes, Vec2 p, double acceptance_radius_m) {
  if (nodes.size() <= 1) return 0;
  if (distance(p, nodes[0]) <= acceptance_radius_m) return 1;
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    const double d = segment_distance(p, nodes[i], nodes[i + 1]);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return static_cast<int>(best + 1);
}

Executive::Executive(const Map& map, const ExecutiveConfig& config)
    : config_(config),
      map_(map),
      field_(map, config.popup_capacity),
      idwa_(config.idwa, config.limits),
      state_limits_(StateLimits::from(config.limits, map.grid())),
      own_threats_(config.popup_capacity) {
  assert(config.validate().ok());
  path_.resize(static_cast<std::size_t>(config_.max_key_nodes));
}

ExecutiveCounters& ExecutiveCounters::operator+=(const ExecutiveCounters& o) {
  ticks += o.ticks;
  stale_ticks += o.stale_ticks;
  invalid_states += o.invalid_states;
  rejected_paths += o.rejected_paths;
  rejected_threats += o.rejected_threats;
  replans_requested += o.replans_requested;
  key_nodes_reached += o.key_nodes_reached;
  replan_retries += o.replan_retries;
  replans_unanswered += o.replans_unanswered;
  commands_accepted += o.commands_accepted;
  commands_rejected += o.commands_rejected;
  give_ways += o.give_ways;
  return *this;
}

void Executive::continue_run(const Executive& before) { run_base_ = before.run_counters(); }

RunCounters Executive::run_counters() const {
  RunCounters r = run_base_;
  r.executive += counters_;
  r.idwa += idwa_.counters();
  return r;
}

Result<void, StaticError> Executive::set_path(std::span<const Vec2> key_nodes_m) {
  const char* problem = nullptr;
  ErrorKind kind = ErrorKind::invalid_argument;
  if (key_nodes_m.empty()) {
    problem = "the path has no key nodes";
  } else if (key_nodes_m.size() > path_.size()) {
    problem = "the path has more key nodes than max_key_nodes";
    kind = ErrorKind::out_of_range;
  } else if (!std::all_of(key_nodes_m.begin(), key_nodes_m.end(), finite)) {
    problem = "a key node is not finite";
  }
  if (problem != nullptr) {
    ++counters_.rejected_paths;
    return StaticError{kind, problem};
  }
  std::copy(key_nodes_m.begin(), key_nodes_m.end(), path_.begin());
  path_len_ = static_cast<int>(key_nodes_m.size());
  // Key node 0 is where the path starts: the vehicle is there (take-off, or the cell it
  // asked to replan from).
  target_ = path_len_ > 1 ? 1 : 0;
  // The first path this executive flies may be one of a mission under way (a restart): the
  // first key node is chosen where the vehicle is, at the next fresh state.
  resume_pending_ = !paths_flown_;
  paths_flown_ = true;
  awaiting_path_ = false;
  if (dead_end() || reason_ == Reason::replan_pending) reason_ = Reason::none;
  subpath_started_ = false;
  return {};
}

void Executive::path_unavailable() {
  awaiting_path_ = false;
  reason_ = Reason::no_path;
}

void Executive::continue_numbering(std::uint32_t plan_id) {
  if (plan_id < 2 || plan_id - 1 <= request_.id) return;
  request_.id = plan_id - 1;
  replans_ = std::max(replans_, static_cast<int>(std::min<std::uint32_t>(request_.id, static_cast<std::uint32_t>(config_.max_replans))));
}

Result<void, StaticError> Executive::command(FlightCommandKind kind, Vec2 goal_m) {
  const char* why = nullptr;
  ErrorKind why_kind = ErrorKind::invalid_argument;
  if (mode_ == Mode::arrived || mode_ == Mode::aborted || abort_commanded_) {
    why = "the flight has ended";
    why_kind = ErrorKind::precondition;
  } else {
    switch (kind) {
      case FlightCommandKind::abort: abort_commanded_ = true; break;
      case FlightCommandKind::hold: hold_commanded_ = true; break;
      case FlightCommandKind::resume:
        if (hold_commanded_) subpath_started_ = false;  // time on hold is not time without progress
        hold_commanded_ = false;
        // After a replan_unanswered hold: ask again, with a fresh set of retries.
        if (reason_ == Reason::replan_unanswered) reask_ = true;
        break;
      case FlightCommandKind::new_goal: {
        const std::optional<Cell> c = finite(goal_m) ? map_.grid().cell_at(goal_m) : std::nullopt;
        if (!finite(goal_m)) {
          why = "goal_m is not finite";
        } else if (!c) {
          why = "goal_m is off the map";
          why_kind = ErrorKind::out_of_range;
        } else if (!map_.is_free(*c)) {
          why = "goal_m is in an obstacle cell";
        } else if (path_len_ == 0) {
          why = "no path flown yet (no mission under way)";
          why_kind = ErrorKind::precondition;
        } else {
          pending_goal_ = true;
          goal_m_ = goal_m;
          if (hold_commanded_) subpath_started_ = false;
          hold_commanded_ = false;
        }
        break;
      }
    }
  }
  if (why != nullptr) {
    ++counters_.commands_rejected;
    return StaticError{why_kind, why};
  }
  ++counters_.commands_accepted;
  return {};
}

ThreatApplied Executive::report_threat(std::uint32_t source, std::int32_t id, Vec2 center_m, double radius_m) noexcept {
  int slot = -1;
  const ThreatApplied a = table().report(source, id, center_m, radius_m, &slot);
  if (a != ThreatApplied::added && a != ThreatApplied::moved) {
    ++counters_.rejected_threats;
    return a;
  }
  field_.set_popup(slot, center_m, radius_m);
  return a;
}

ThreatApplied Executive::withdraw_threat(std::uint32_t source, std::int32_t id) noexcept {
  ThreatTable& t = table();
  int slot = -1;
  const ThreatApplied a = t.withdraw(source, id, &slot);
  if (a != ThreatApplied::withdrawn) return a;
  // The table moved its last entry into the freed slot: the field's slots follow.
  const int last = t.size();
  if (slot != last) field_.set_popup(slot, t.known()[static_cast<std::size_t>(slot)].center_m, t.known()[static_cast<std::size_t>(slot)].radius_m);
  field_.remove_popup(last);
  return a;
}

void Executive::use_threat_table(ThreatTable& table) noexcept {
  assert(table.capacity() <= config_.popup_capacity);
  const int had = threats().size();
  lent_ = &table;
  own_threats_.clear();
  // The field's slots are the table's entries, in its order (what reporting them one by one
  // in that order gave before the table was shared).
  const std::span<const KnownPopup> known = table.known();
  for (std::size_t i = 0; i < known.size(); ++i) field_.set_popup(static_cast<int>(i), known[i].center_m, known[i].radius_m);
  for (int i = static_cast<int>(known.size()); i < had; ++i) field_.remove_popup(i);
}

StateFault Executive::state_fault(const ExecutiveInputs& in) const {
  // The state itself: the rule the DDS adapter applies to every sample (state_limits.hpp).
  if (StateFault f = check_state(in.state, state_limits_)) return f;
  // Its stamp: a stamp from the future (beyond one period of clock skew) is as bad as none.
  if (!std::isfinite(in.state_stamp_s)) return {"state_stamp_s", "not finite", in.state_stamp_s};
  if (in.state_stamp_s > in.now_s + config_.idwa.control_period_s)
    return {"state_stamp_s", "more than one control period in the future", in.state_stamp_s};
  return {};
}

void Executive::set_fleet(std::int32_t vehicle_id, double separation_m) {
  vehicle_id_ = vehicle_id;
  if (std::isfinite(separation_m) && separation_m > 0.0) separation_m_ = separation_m;
}

void Executive::load_others(const ExecutiveInputs& in) {
  int n = 0;
  for (const OtherVehicle& o : in.others) {
    if (n >= kMaxMovingDisks) break;
    if (o.id == vehicle_id_) continue;
    const VehicleState& st = o.state;
    if (!finite(st.position_m) || !std::isfinite(st.heading_rad) || !std::isfinite(st.v_mps) || !std::isfinite(o.stamp_s)) continue;
    const Vec2 vel = Vec2{std::cos(st.heading_rad), std::sin(st.heading_rad)} * st.v_mps;
    const double age = std::max(0.0, in.now_s - o.stamp_s);
    disk_ids_[static_cast<std::size_t>(n)] = o.id;
    disks_[static_cast<std::size_t>(n++)] = {st.position_m + vel * age, vel, separation_m_};
  }
  disk_count_ = n;
  idwa_.set_moving_disks({disks_.data(), static_cast<std::size_t>(n)});
}

int Executive::nearest_ahead(Vec2 p, Vec2 goal, double range_m, std::int32_t below_id) const {
  int best = -1;
  double best_d = range_m;
  for (int k = 0; k < disk_count_; ++k) {
    const Vec2 q = disks_[static_cast<std::size_t>(k)].position_m;
    const double d = distance(p, q);
    if (disk_ids_[static_cast<std::size_t>(k)] < below_id && d < best_d && (q - p).dot(goal - p) > 0.0) {
      best = k;
      best_d = d;
    }
  }
  return best;
}

bool Executive::give_way(const ExecutiveInputs& in, Vec2 goal) {
  const Vec2 p = in.state.position_m;
  const double range = kGiveWayRangeSeparations * separation_m_;
  if (!giving_way_) {
    // A standoff: no approach for give_way_after_s, and a vehicle ahead close by. The one of
    // the lower id has right of way (a total order: in any standoff one vehicle never gives way).
    if (in.now_s - best_time_ <= config_.give_way_after_s) return false;
    const int to = nearest_ahead(p, goal, range, vehicle_id_);
    if (to < 0) return false;
    giving_way_ = true;
    give_way_to_ = disk_ids_[static_cast<std::size_t>(to)];
    give_way_since_ = in.now_s;
    have_hold_point_ = false;
    ++counters_.give_ways;
  }
  int j = -1;
  for (int k = 0; k < disk_count_; ++k)
    if (disk_ids_[static_cast<std::size_t>(k)] == give_way_to_) j = k;
  const Vec2 q = j >= 0 ? disks_[static_cast<std::size_t>(j)].position_m : p;
  if (j < 0 || (q - p).dot(goal - p) <= 0.0 || in.now_s - give_way_since_ > config_.give_way_timeout_s) {
    // It has passed (or gone, or the wait is over): on again, the sub-path's timers from now.
    giving_way_ = false;
    start_subpath(in.now_s, p);
    return false;
  }
  give_way_from_ = q;
  return true;
}

void Executive::back_off(const ExecutiveInputs& in) {
  const Vec2 p = in.state.position_m;
  const double range = kGiveWayRangeSeparations * separation_m_;
  const Vec2 away = p - give_way_from_;
  const double d = away.norm();
  if (d < range && d > 1e-9) {
    // Back off to the right (keep right): facing it, its right rear, the way away from it
    // turned 45 degrees counter-clockwise.
    const Vec2 u = away * (1.0 / d);
    const double c = std::numbers::sqrt2 / 2.0;
    const Vec2 back = p + Vec2{c * (u.x - u.y), c * (u.x + u.y)} * range;
    have_hold_point_ = false;
    fly_to(in.state, back, back, std::numeric_limits<double>::infinity());
  } else {
    hold(in, true);  // far enough: wait where it is for the other to pass
  }
  reason_ = Reason::none;
  out_.reason = Reason::give_way;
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
  fly_to(in.state, hold_point_, hold_point_, config_.limits.v_min_mps);
}

void Executive::fly_to(const VehicleState& s, Vec2 goal, Vec2 final_goal, double v_cap_mps) {
  // IDWA's heading term aims at `goal` (the key node), or at `final_goal` with
  // idwa.heading_to_goal (classic DWA); local_goal_m stays the key node the mode logic flies to.
  const IdwaDecision& d = idwa_.step(s, goal, final_goal, field_, v_cap_mps);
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
  if (why != Reason::new_goal) {
    if (replans_ >= config_.max_replans) {
      reason_ = Reason::replan_limit;
      return;
    }
    ++replans_;
  }
  request_.has_goal = why == Reason::new_goal;
  if (request_.has_goal) request_.goal_m = goal_m_;
  request_.retry = 0;
  ask(why, in.state.position_m, in.now_s);
}

void Executive::ask(Reason why, Vec2 from_m, double now_s) {
  ++counters_.replans_requested;
  request_.id += 1;
  request_.reason = why;
  request_.from_m = from_m;
  request_.time_s = now_s;
  out_.replan_requested = true;
  awaiting_path_ = true;
  reason_ = Reason::replan_pending;
}

}  // namespace hexnav::executive
