#pragma once

// Samples <-> the executive core's types (docs/executive.md#the-dds-service-hexnav-executive):
// what the loop accepts from the wire, what it rejects (with the field and a static reason),
// and how it fills what it writes. Everything here runs inside the real-time loop: no
// allocation, no throwing, no I/O.

#include <cstdint>
#include <limits>
#include <span>

#include <dds/dds.h>

#include "hexnav/dds/topics.hpp"
#include "hexnav/executive/adapter/fixed_text.hpp"
#include "hexnav/executive/adapter/telemetry.hpp"
#include "hexnav/executive/adapter/threat_changes.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/executive/state_limits.hpp"

namespace hexnav::executive::adapter {

// Why a sample was not used: the IDL field that was wrong, what was wrong with it (both static
// strings), the element index for sequence fields (-1: none) and the offending value (NaN when
// there is none to show).
struct BadField {
  const char* field = nullptr;
  const char* what = nullptr;
  std::int64_t index = -1;
  double value = std::numeric_limits<double>::quiet_NaN();
  bool has_value = false;
};

enum class Verdict : std::uint8_t {
  accepted,
  rejected,  // faulty: counted in ExecutiveStatus, last_error says why
  ignored,   // not for this executive (another vehicle): silently skipped
};

// ---- VehicleState ---------------------------------------------------------------------------

// The bounds a vehicle state must lie in are the core's StateLimits
// (hexnav/executive/state_limits.hpp): one rule for the adapter and the executive.

struct StateResult {
  Verdict verdict = Verdict::rejected;
  BadField why;
};

// A VehicleState for `vehicle_id` into the core's VehicleState. Rejected, in this order: what
// check_state() finds wrong (non-finite x/y/heading/v/omega; v < 0 or v > 2 v_max; |omega| > 2
// omega_max; |heading| > pi + 1e-6; a position more than 10 km outside the map's bounding box);
// seq not above `last_seq` (stale or duplicate). Another vehicle's state: ignored. `out` is
// written only when accepted.
StateResult to_core(const hexnav_msg_VehicleState& m, std::uint32_t vehicle_id, std::uint64_t last_seq,
                    const StateLimits& limits, VehicleState& out) noexcept;

// Mission time in seconds from nanoseconds, on the control-period grid: whole periods count as
// k * period_s (exactly the k * dt of `hexnav fly`, which a plain ns * 1e-9 is not), the rest
// as ns * 1e-9. period_ns <= 0: ns * 1e-9.
double mission_time_s(std::int64_t ns, std::int64_t period_ns, double period_s) noexcept;
std::int64_t to_ns(double seconds) noexcept;

// ---- GlobalPath -----------------------------------------------------------------------------

enum class PathAction : std::uint8_t {
  fly,            // a new plan (PLAN_OK) for the current mission: set_path(its key nodes)
  unavailable,    // PLAN_NO_PATH / PLAN_REJECTED answering the outstanding replan: path_unavailable()
  no_plan,        // the mission's initial plan failed: nothing to fly (the simulator ends it)
  other_mission,  // for another mission of this vehicle: kept until that mission is current
  ignored,        // another vehicle, not above the plan flown/answered, or an answer not awaited
  rejected,       // faulty: counted
};
const char* to_string(PathAction a);

struct PathContext {
  std::uint32_t vehicle_id = 1;
  std::uint64_t mission_id = 0;              // the current mission (0: none yet)
  std::uint32_t last_plan_id = 0;            // the newest plan flown or answered in this mission
  std::uint32_t outstanding_request_id = 0;  // the replan request awaiting an answer (0: none)
  int max_key_nodes = ExecutiveConfig{}.max_key_nodes;
};

struct PathResult {
  PathAction action = PathAction::rejected;
  BadField why;
};

// What to do with a GlobalPath, in this order: another vehicle -> ignored; another mission (or
// no mission yet) -> other_mission; plan_id not above last_plan_id -> ignored (a planner
// answering again changes nothing, docs/dds.md); unknown status -> rejected; PLAN_NO_PATH /
// PLAN_REJECTED -> unavailable when plan_id = 1 + the outstanding request, no_plan for plan 1,
// ignored otherwise; PLAN_OK -> gap_pct and optimum_cost must each be -1 or finite and >= 0,
// key_nodes_m must hold 1..max_key_nodes finite points, then fly.
PathResult check_path(const hexnav_msg_GlobalPath& m, const PathContext& ctx) noexcept;

// Copies the key nodes (as check_path accepted them) into out; returns the part filled.
std::span<const Vec2> key_nodes(const hexnav_msg_GlobalPath& m, std::span<Vec2> out) noexcept;

// ---- ThreatReport ---------------------------------------------------------------------------

enum class ThreatAction : std::uint8_t {
  report,    // a live threat: report_popup(id, centre, radius)
  withdraw,  // its instance was disposed: the threat is gone, withdraw_popup(id)
  keep,      // its writers are gone but nobody said the threat is: keep avoiding it
  rejected,
};

struct ThreatResult {
  ThreatAction action = ThreatAction::rejected;
  BadField why;
};

// A threat sample (valid or a key-only notice) into what to do. A live report needs
// source_id > 0, threat_id >= 0, a finite centre with |x|, |y| <= limits.max_center_m and a
// radius in (0, limits.max_radius_m] m (implausible otherwise: rejected).
ThreatResult check_threat(const hexnav_msg_ThreatReport& m, const dds_sample_info_t& info, const ThreatLimits& limits = {}) noexcept;

// ---- FlightCommand --------------------------------------------------------------------------

struct FlightCommandResult {
  Verdict verdict = Verdict::rejected;
  BadField why;
  FlightCommandKind kind = FlightCommandKind::hold;
  Vec2 goal_m;
  bool in_window = false;  // last_seq < seq <= the window's end: taking it moves the mark
};

// The default of CommandSeqRule::window (hexnav-executive --command-seq-window): 7 days of
// microseconds, far beyond any clock difference between a ground station and a vehicle.
inline constexpr std::uint64_t kDefaultCommandSeqWindow = 7ULL * 86400ULL * 1000000ULL;

// How far a command's seq may lead (docs/dds.md#commands): above the larger of the last seq
// taken and the executive's wall clock in microseconds (hexnav command's default numbering) by
// at most `window`. A seq beyond it would make every later command stale.
struct CommandSeqRule {
  std::uint64_t last_seq = 0;  // the highest seq taken (accepted) so far
  std::uint64_t wall_us = 0;   // the executive's CLOCK_REALTIME, microseconds
  std::uint64_t window = kDefaultCommandSeqWindow;
};

// A ground station's command for `vehicle_id`, in this order: another vehicle -> ignored; an
// unknown kind -> rejected; an ABORT -> accepted whatever its seq (an authorised abort is always
// taken; the mark does not move unless its seq is in the window); otherwise seq 0 or not above
// rule.last_seq -> rejected (stale or duplicate), seq beyond max(last_seq, wall_us) + window ->
// rejected (too far ahead); a NEW_GOAL with a non-finite goal -> rejected. Whether the goal is on
// the map, in a free cell, and whether the flight takes commands at all is the core's
// (Executive::command). `in_window` says whether an accepted command may move the mark.
FlightCommandResult check_flight_command(const hexnav_msg_FlightCommand& m, std::uint32_t vehicle_id, const CommandSeqRule& rule) noexcept;

// ---- what the executive writes ---------------------------------------------------------------

struct CommandContext {
  std::uint32_t vehicle_id = 1;
  std::int64_t stamp_ns = 0;
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;  // 0 when the command is a blind hold (no usable state)
  std::uint64_t tick = 0;
  std::uint32_t plan_id = 0;
  std::uint32_t replan_request_id = 0;
  float cycle_us = 0.0F;
};
void fill_command(hexnav_msg_VelocityCommand& c, const ExecutiveOutput& out, const CommandContext& ctx) noexcept;

// avoid must have room for kMaxThreats (reserve()); known pop-ups beyond it are left out. Each
// Disk carries its threat's key (source_id, threat_id), the core's key of the pop-up.
void fill_replan_request(hexnav_msg_ReplanRequest& r, std::uint32_t vehicle_id, std::uint64_t mission_id,
                         const ReplanRequest& request, std::span<const KnownPopup> known, double inflation_m) noexcept;

struct StatusContext {
  std::uint32_t vehicle_id = 1;
  std::int64_t stamp_ns = 0;
  std::uint64_t mission_id = 0;
  const Executive* exec = nullptr;  // nullptr: no mission yet (mode idle)
  hexnav_msg_LoopMode loop = hexnav_msg_LOOP_REALTIME;
  bool realtime_sched = false;
  bool memory_locked = false;
  std::uint32_t plan_id = 0;
  float period_s = 0.1F;
  std::uint32_t window_ticks = 0;
  hexnav_msg_CycleStats cycle{};
  ServiceCounters counters;
  bool planner_alive = false;
  const char* last_error = "";
  const CommandAck* ack = nullptr;  // nullptr: none yet
};
void fill_status(hexnav_msg_ExecutiveStatus& s, const StatusContext& ctx) noexcept;

// ---- messages ---------------------------------------------------------------------------------

// "vehicle_state(vehicle 1, seq 7).v_mps: must be in [0, 2 v_max] (got -5)"
void describe_rejection(ErrorText& out, const hexnav_msg_VehicleState& m, const BadField& why) noexcept;
// "global_path(vehicle 1, mission 7, plan 2).key_nodes_m[3]: not finite"
void describe_rejection(ErrorText& out, const hexnav_msg_GlobalPath& m, const BadField& why) noexcept;
// "threat_report(source 1, threat 3).radius_m: must be finite and in (0, 1e6] m (got nan)"
void describe_rejection(ErrorText& out, const hexnav_msg_ThreatReport& m, const BadField& why) noexcept;
// "flight_command(vehicle 1, seq 4).kind: unknown kind (got 9)"
void describe_rejection(ErrorText& out, const hexnav_msg_FlightCommand& m, const BadField& why) noexcept;

}  // namespace hexnav::executive::adapter
