#include "hexnav/executive/adapter/conversions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#include "hexnav/executive/wire/modes.hpp"

namespace hexnav::executive::adapter {

namespace {

BadField reject(const char* field, const char* what) noexcept { return {field, what, -1, 0.0, false}; }
BadField reject(const char* field, const char* what, double value) noexcept { return {field, what, -1, value, true}; }

// Enums arrive as whatever 32 bits the sender wrote; look at them as integers so an
// out-of-range value is a rejected sample, not undefined behaviour (loading a C enum outside
// its enumerators' range is; UBSan's enum check reported it here).
template <class E>
std::int32_t wire_value(const E& e) noexcept {
  static_assert(sizeof(E) == sizeof(std::int32_t));
  std::int32_t v = 0;
  std::memcpy(&v, &e, sizeof v);
  return v;
}

void add_why(ErrorText& out, const BadField& why) noexcept {
  out.add(".").add(why.field != nullptr ? why.field : "?");
  if (why.index >= 0) out.add("[").add_int(why.index).add("]");
  out.add(": ").add(why.what != nullptr ? why.what : "rejected");
  if (why.has_value) out.add(" (got ").add_number(why.value).add(")");
}

}  // namespace

StateResult to_core(const hexnav_msg_VehicleState& m, std::uint32_t vehicle_id, std::uint64_t last_seq,
                    const StateLimits& limits, VehicleState& out) noexcept {
  if (m.vehicle_id != vehicle_id) return {Verdict::ignored, {}};
  // The executive core applies the very same rule to what it is given (state_limits.hpp).
  if (const StateFault f = check_state(m.x_m, m.y_m, m.heading_rad, m.v_mps, m.omega_radps, limits))
    return {Verdict::rejected, reject(f.field, f.what, f.value)};
  if (m.seq <= last_seq)
    return {Verdict::rejected, reject("seq", "not above the last accepted seq (stale or duplicate)", static_cast<double>(m.seq))};
  out.position_m = {m.x_m, m.y_m};
  out.heading_rad = m.heading_rad;
  out.v_mps = m.v_mps;
  out.omega_radps = m.omega_radps;
  return {Verdict::accepted, {}};
}

double mission_time_s(std::int64_t ns, std::int64_t period_ns, double period_s) noexcept {
  if (period_ns <= 0) return static_cast<double>(ns) * 1e-9;
  const std::int64_t k = ns / period_ns;
  const std::int64_t rest = ns % period_ns;
  const double whole = static_cast<double>(k) * period_s;
  return rest == 0 ? whole : whole + static_cast<double>(rest) * 1e-9;
}

std::int64_t to_ns(double seconds) noexcept {
  if (!std::isfinite(seconds)) return 0;
  const double ns = std::clamp(seconds * 1e9, -9.2e18, 9.2e18);
  return static_cast<std::int64_t>(std::llround(ns));
}

const char* to_string(PathAction a) {
  switch (a) {
    case PathAction::fly: return "fly";
    case PathAction::unavailable: return "unavailable";
    case PathAction::no_plan: return "no_plan";
    case PathAction::other_mission: return "other_mission";
    case PathAction::ignored: return "ignored";
    case PathAction::rejected: return "rejected";
  }
  return "?";
}

PathResult check_path(const hexnav_msg_GlobalPath& m, const PathContext& ctx) noexcept {
  if (m.vehicle_id != ctx.vehicle_id) return {PathAction::ignored, {}};
  if (ctx.mission_id == 0 || m.mission_id != ctx.mission_id) return {PathAction::other_mission, {}};
  if (m.plan_id <= ctx.last_plan_id) return {PathAction::ignored, {}};
  switch (wire_value(m.status)) {
    case hexnav_msg_PLAN_OK: break;
    case hexnav_msg_PLAN_NO_PATH:
    case hexnav_msg_PLAN_REJECTED:
      if (ctx.outstanding_request_id > 0 && m.plan_id == 1 + ctx.outstanding_request_id) return {PathAction::unavailable, {}};
      if (m.plan_id == 1) return {PathAction::no_plan, {}};
      return {PathAction::ignored, {}};
    default:
      return {PathAction::rejected, reject("status", "unknown plan status", static_cast<double>(wire_value(m.status)))};
  }
  // The certificate (docs/dds.md): -1 (none) or a finite value >= 0; NaN fails both tests.
  const auto certificate_ok = [](double v) { return v == -1.0 || (std::isfinite(v) && v >= 0.0); };
  if (!certificate_ok(m.gap_pct))
    return {PathAction::rejected, reject("gap_pct", "must be -1 (no certificate) or finite and >= 0", m.gap_pct)};
  if (!certificate_ok(m.optimum_cost))
    return {PathAction::rejected, reject("optimum_cost", "must be -1 (unknown) or finite and >= 0", m.optimum_cost)};
  if (m.optimum_turns < -1)
    return {PathAction::rejected, reject("optimum_turns", "must be -1 (unknown) or >= 0", static_cast<double>(m.optimum_turns))};
  const std::uint32_t n = m.key_nodes_m._length;
  if (n < 1 || static_cast<std::int64_t>(n) > ctx.max_key_nodes || m.key_nodes_m._buffer == nullptr)
    return {PathAction::rejected, reject("key_nodes_m", "must hold 1..max_key_nodes (4096) points", static_cast<double>(n))};
  for (std::uint32_t i = 0; i < n; ++i) {
    const hexnav_msg_Point2& p = m.key_nodes_m._buffer[i];
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
      BadField r = reject("key_nodes_m", "not finite", std::isfinite(p.x_m) ? p.y_m : p.x_m);
      r.index = i;
      return {PathAction::rejected, r};
    }
  }
  return {PathAction::fly, {}};
}

std::span<const Vec2> key_nodes(const hexnav_msg_GlobalPath& m, std::span<Vec2> out) noexcept {
  const std::size_t n = std::min<std::size_t>(m.key_nodes_m._length, out.size());
  for (std::size_t i = 0; i < n; ++i) out[i] = {m.key_nodes_m._buffer[i].x_m, m.key_nodes_m._buffer[i].y_m};
  return {out.data(), n};
}

ThreatResult check_threat(const hexnav_msg_ThreatReport& m, const dds_sample_info_t& info, const ThreatLimits& limits) noexcept {
  // A disposed instance is a threat gone: on a key-only notice or on the sample itself
  // (docs/dds.md#topics, "Disposal"). A sensor that dies does not make its threats go away:
  // with no writer left the executive keeps what it knows (and flies a sample that came with
  // the notice).
  if (info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED) return {ThreatAction::withdraw, {}};
  if (!info.valid_data) {
    if (info.instance_state == DDS_IST_NOT_ALIVE_NO_WRITERS) return {ThreatAction::keep, {}};
    return {ThreatAction::rejected, reject("valid_data", "an alive instance without data")};
  }
  const auto bad = [](BadField r) { return ThreatResult{ThreatAction::rejected, r}; };
  if (m.source_id == 0) return bad(reject("source_id", "must be > 0 (the writer's id)", 0.0));
  if (m.threat_id < 0) return bad(reject("threat_id", "must be >= 0", m.threat_id));
  if (!std::isfinite(m.center_m.x_m)) return bad(reject("center_m.x_m", "not finite", m.center_m.x_m));
  if (!std::isfinite(m.center_m.y_m)) return bad(reject("center_m.y_m", "not finite", m.center_m.y_m));
  if (std::fabs(m.center_m.x_m) > limits.max_center_m) return bad(reject("center_m.x_m", "implausible: beyond --threat-max-center", m.center_m.x_m));
  if (std::fabs(m.center_m.y_m) > limits.max_center_m) return bad(reject("center_m.y_m", "implausible: beyond --threat-max-center", m.center_m.y_m));
  if (!std::isfinite(m.radius_m) || m.radius_m <= 0.0) return bad(reject("radius_m", "must be finite and > 0 m", m.radius_m));
  if (m.radius_m > limits.max_radius_m) return bad(reject("radius_m", "implausible: above --threat-max-radius", m.radius_m));
  return {ThreatAction::report, {}};
}

FlightCommandResult check_flight_command(const hexnav_msg_FlightCommand& m, std::uint32_t vehicle_id, const CommandSeqRule& rule) noexcept {
  FlightCommandResult r;
  if (m.vehicle_id != vehicle_id) {
    r.verdict = Verdict::ignored;
    return r;
  }
  switch (wire_value(m.kind)) {
    case hexnav_msg_FLIGHT_COMMAND_ABORT: r.kind = FlightCommandKind::abort; break;
    case hexnav_msg_FLIGHT_COMMAND_HOLD: r.kind = FlightCommandKind::hold; break;
    case hexnav_msg_FLIGHT_COMMAND_RESUME: r.kind = FlightCommandKind::resume; break;
    case hexnav_msg_FLIGHT_COMMAND_NEW_GOAL: r.kind = FlightCommandKind::new_goal; break;
    default:
      r.why = reject("kind", "unknown kind (ABORT, HOLD, RESUME, NEW_GOAL)", wire_value(m.kind));
      return r;
  }
  const std::uint64_t base = std::max(rule.last_seq, rule.wall_us);
  const std::uint64_t end = base > UINT64_MAX - rule.window ? UINT64_MAX : base + rule.window;
  r.in_window = m.seq != 0 && m.seq > rule.last_seq && m.seq <= end;
  if (r.kind == FlightCommandKind::abort) {
    r.verdict = Verdict::accepted;  // whatever its seq: nothing locks out an authorised abort
    return r;
  }
  if (m.seq == 0 || m.seq <= rule.last_seq) {
    r.why = reject("seq", "not above the last command taken (stale or duplicate)", static_cast<double>(m.seq));
    return r;
  }
  if (!r.in_window) {
    r.why = reject("seq", "too far ahead of the last command taken and of the executive's clock (beyond --command-seq-window)",
                   static_cast<double>(m.seq));
    return r;
  }
  if (r.kind == FlightCommandKind::new_goal) {
    if (!std::isfinite(m.goal_m.x_m)) {
      r.why = reject("goal_m.x_m", "not finite", m.goal_m.x_m);
      return r;
    }
    if (!std::isfinite(m.goal_m.y_m)) {
      r.why = reject("goal_m.y_m", "not finite", m.goal_m.y_m);
      return r;
    }
    r.goal_m = {m.goal_m.x_m, m.goal_m.y_m};
  }
  r.verdict = Verdict::accepted;
  return r;
}

void fill_command(hexnav_msg_VelocityCommand& c, const ExecutiveOutput& out, const CommandContext& ctx) noexcept {
  c.vehicle_id = ctx.vehicle_id;
  c.stamp_ns = ctx.stamp_ns;
  c.seq = ctx.seq;
  c.state_seq = ctx.state_seq;
  c.tick = ctx.tick;
  c.v_mps = out.command.v_mps;
  c.omega_radps = out.command.omega_radps;
  c.mode = to_msg(out.mode);
  c.reason = to_msg(out.reason);
  c.subpath = out.subpath;
  c.plan_id = ctx.plan_id;
  c.replan_request_id = ctx.replan_request_id;
  c.fallback = out.idwa_ran && out.idwa.fallback;
  c.cycle_us = ctx.cycle_us;
}

void fill_replan_request(hexnav_msg_ReplanRequest& r, std::uint32_t vehicle_id, std::uint64_t mission_id,
                         const ReplanRequest& request, std::span<const KnownPopup> known, double inflation_m) noexcept {
  r.vehicle_id = vehicle_id;
  r.stamp_ns = to_ns(request.time_s);
  r.mission_id = mission_id;
  r.request_id = request.id;
  r.reason = to_replan_msg(request.reason).value_or(hexnav_msg_REPLAN_SUBPATH_BLOCKED);
  r.from_m = {request.from_m.x, request.from_m.y};
  const std::size_t n = std::min<std::size_t>({known.size(), static_cast<std::size_t>(kMaxThreats), r.avoid._maximum});
  for (std::size_t i = 0; i < n; ++i) {
    r.avoid._buffer[i].source_id = known[i].source;
    r.avoid._buffer[i].threat_id = known[i].id;
    r.avoid._buffer[i].center_m = {known[i].center_m.x, known[i].center_m.y};
    r.avoid._buffer[i].radius_m = known[i].radius_m;
  }
  r.avoid._length = static_cast<std::uint32_t>(n);
  r.inflation_m = inflation_m;
  r.has_goal = request.has_goal;
  r.goal_m = {request.goal_m.x, request.goal_m.y};
}

void fill_status(hexnav_msg_ExecutiveStatus& s, const StatusContext& ctx) noexcept {
  s.vehicle_id = ctx.vehicle_id;
  s.stamp_ns = ctx.stamp_ns;
  s.mission_id = ctx.mission_id;
  s.loop = ctx.loop;
  s.realtime_sched = ctx.realtime_sched;
  s.memory_locked = ctx.memory_locked;
  s.plan_id = ctx.plan_id;
  s.period_s = ctx.period_s;
  s.window_ticks = ctx.window_ticks;
  s.cycle = ctx.cycle;
  s.stale_ticks = ctx.counters.stale_ticks;
  s.rejected_states = ctx.counters.rejected_states;
  s.rejected_paths = ctx.counters.rejected_paths;
  s.rejected_threats = ctx.counters.rejected_threats;
  s.rejected_missions = ctx.counters.rejected_missions;
  s.fallbacks = ctx.counters.fallbacks;
  s.sync_timeouts = ctx.counters.sync_timeouts;
  s.planner_alive = ctx.planner_alive;
  s.replan_retries = ctx.counters.replan_retries;
  s.replans_unanswered = ctx.counters.replans_unanswered;
  s.commands_accepted = ctx.counters.commands_accepted;
  s.commands_rejected = ctx.counters.commands_rejected;
  s.command_seq = ctx.ack != nullptr ? ctx.ack->seq : 0;
  s.command_accepted = ctx.ack != nullptr && ctx.ack->accepted;
  {
    const char* why = ctx.ack != nullptr ? ctx.ack->reason.c_str() : "";
    std::size_t i = 0;
    for (; i + 1 < sizeof s.command_reason && why[i] != '\0'; ++i) s.command_reason[i] = why[i];
    s.command_reason[i] = '\0';
  }
  if (ctx.exec != nullptr) {
    const ExecutiveOutput& out = ctx.exec->last();
    s.mode = to_msg(out.mode);
    s.reason = to_msg(out.reason);
    s.subpath = out.subpath;
    s.key_node = out.key_node;
    s.local_goal_m = {out.local_goal_m.x, out.local_goal_m.y};
    s.clearance_m = out.clearance_m;
    s.known_threats = static_cast<std::int32_t>(ctx.exec->known_popups().size());
    s.replans = ctx.exec->replans();
  } else {
    s.mode = hexnav_msg_MODE_IDLE;
    s.reason = hexnav_msg_HOLD_NONE;
    s.subpath = 0;
    s.key_node = 0;
    s.local_goal_m = {0.0, 0.0};
    s.clearance_m = 0.0;
    s.known_threats = 0;
    s.replans = 0;
  }
  const char* e = ctx.last_error != nullptr ? ctx.last_error : "";
  std::size_t i = 0;
  for (; i + 1 < sizeof s.last_error && e[i] != '\0'; ++i) s.last_error[i] = e[i];
  s.last_error[i] = '\0';
}

void describe_rejection(ErrorText& out, const hexnav_msg_VehicleState& m, const BadField& why) noexcept {
  out.clear();
  out.add("vehicle_state(vehicle ").add_uint(m.vehicle_id).add(", seq ").add_uint(m.seq).add(")");
  add_why(out, why);
}

void describe_rejection(ErrorText& out, const hexnav_msg_GlobalPath& m, const BadField& why) noexcept {
  out.clear();
  out.add("global_path(vehicle ").add_uint(m.vehicle_id).add(", mission ").add_uint(m.mission_id).add(", plan ");
  out.add_uint(m.plan_id).add(")");
  add_why(out, why);
}

void describe_rejection(ErrorText& out, const hexnav_msg_FlightCommand& m, const BadField& why) noexcept {
  out.clear();
  out.add("flight_command(vehicle ").add_uint(m.vehicle_id).add(", seq ").add_uint(m.seq).add(")");
  add_why(out, why);
}

void describe_rejection(ErrorText& out, const hexnav_msg_ThreatReport& m, const BadField& why) noexcept {
  out.clear();
  out.add("threat_report(source ").add_uint(m.source_id).add(", threat ").add_int(m.threat_id).add(")");
  add_why(out, why);
}

}  // namespace hexnav::executive::adapter
