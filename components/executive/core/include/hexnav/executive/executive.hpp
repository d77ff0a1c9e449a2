#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexnav/common/map.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/common/threat_field.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/executive/idwa.hpp"
#include "hexnav/executive/state_machine.hpp"
#include "hexnav/executive/state_limits.hpp"
#include "hexnav/executive/threat_table.hpp"

namespace hexnav::executive {

// Fleets: how near (in separations) another vehicle ahead makes a standoff, and how far a
// vehicle giving way backs off from it.
inline constexpr double kGiveWayRangeSeparations = 2.0;

// Executive parameters. One struct, one validate() (docs/architecture.md, Conventions); units in
// names. The rules, ranges and docs rows live in executive_params() (below).
struct ExecutiveConfig {
  VehicleLimits limits;
  IdwaConfig idwa;
  double acceptance_radius_m = 200.0;  // a key node counts as reached inside this
  double state_timeout_s = 0.35;       // older vehicle state is stale (3.5 control periods)
  double avoid_range_m = 600.0;        // a known pop-up this close means mode avoiding
  double block_timeout_s = 60.0;       // no approach to the key node for this long: replan
  double progress_m = 50.0;            // what counts as approaching (the best distance must drop this much)
  // Moving less than stall_speed_mps * stall_timeout_s in stall_timeout_s while following: IDWA
  // is stuck in front of something (a pop-up in a gap it cannot circle): replan.
  double stall_speed_mps = 1.0;
  double stall_timeout_s = 10.0;
  int max_replans = 16;
  // A replan request unanswered for replan_timeout_s (mission time) is asked again (a new
  // request id), at most replan_retries times; then the executive holds, replan_unanswered.
  double replan_timeout_s = 20.0;
  int replan_retries = 2;
  // Fleets, a standoff (docs/executive.md#giving-way): no approach to the key node for
  // give_way_after_s with another vehicle ahead within kGiveWayRangeSeparations separations. The
  // vehicle of the higher id gives way (backs off to its right rear, then waits) until the other is no
  // longer ahead, or for at most give_way_timeout_s; its sub-path timers then start again.
  double give_way_after_s = 3.0;
  double give_way_timeout_s = 60.0;
  int max_key_nodes = 4096;            // capacity of the path buffer
  int popup_capacity = 32;             // pop-ups known at once

  // Ok when usable, else an Error at the key and what is wrong (executive_params()).
  Result<void> validate() const;
  // Applies a scenario's `uav:` overrides (docs/executive.md#parameters lists the names) to the
  // defaults; an unknown name or a bad value is an Error at that FILE:LINE.
  static Result<ExecutiveConfig> from_overrides(const std::vector<UavOverride>& overrides, std::string_view source);
};

// The executive's parameter table (common/param_table.hpp): the vehicle limits, IDWA's and the
// executive's own, with their `uav:` keys, units, ranges and cross-field rules. It is
// validate(), from_overrides() and the docs/executive.md#parameters table.
const params::Table<ExecutiveConfig>& executive_params();

// Another vehicle of the fleet, as its own VehicleState reports it (docs/executive.md#fleets).
struct OtherVehicle {
  std::int32_t id = 0;
  VehicleState state;
  double stamp_s = 0.0;  // when it was measured
};

// What the executive is given each tick. The vehicle state comes with the time it was measured.
struct ExecutiveInputs {
  double now_s = 0.0;
  bool has_state = false;
  VehicleState state;
  double state_stamp_s = 0.0;
  bool abort = false;
  // A threat was reported that the caller could not keep (its table is full): the vehicle may
  // be flying into a threat it does not know, so it holds (Reason::threats_unknown) until false.
  bool threats_unknown = false;
  // Fleets: the other vehicles' latest states (not owned; valid during step()). Each is a disk of
  // the fleet's separation moving straight along its velocity, extrapolated from its stamp to
  // now_s (set_fleet). Empty for a lone vehicle. Non-finite states are ignored.
  std::span<const OtherVehicle> others;
};

// A ground station's command (docs/executive.md#ground-station-commands), as the core takes it.
enum class FlightCommandKind : std::uint8_t { abort, hold, resume, new_goal };
const char* to_string(FlightCommandKind kind);


// A request for a new global path from where the vehicle is. Whoever answers it (the mission
// planner) treats the pop-ups it knows as obstacles: known_popups() is the executive's list
// (docs/executive.md#replanning).
struct ReplanRequest {
  std::uint32_t id = 0;  // increments per request
  Reason reason = Reason::none;
  Vec2 from_m;
  double time_s = 0.0;
  bool has_goal = false;  // a new goal (Reason::new_goal): plan to goal_m instead of the mission's
  Vec2 goal_m;
  int retry = 0;          // 0: the first ask; 1..replan_retries: asked again after replan_timeout_s
};

// Fallbacks and rejected candidates are IDWA's: idwa().counters().
struct ExecutiveCounters {
  std::uint64_t ticks = 0;
  std::uint64_t stale_ticks = 0;
  std::uint64_t invalid_states = 0;
  std::uint64_t rejected_paths = 0;
  std::uint64_t rejected_threats = 0;
  std::uint64_t replans_requested = 0;
  std::uint64_t key_nodes_reached = 0;
  std::uint64_t replan_retries = 0;     // requests asked again after replan_timeout_s
  std::uint64_t replans_unanswered = 0; // holds with Reason::replan_unanswered
  std::uint64_t commands_accepted = 0;  // ground-station commands
  std::uint64_t commands_rejected = 0;
  std::uint64_t give_ways = 0;          // standoffs this vehicle gave way in (Reason::give_way)
  ExecutiveCounters& operator+=(const ExecutiveCounters& o);
};

// A run's counters: those of the executives one continues (a service's earlier missions,
// Executive::continue_run) and its own, the executive's and IDWA's.
struct RunCounters {
  ExecutiveCounters executive;
  IdwaCounters idwa;
};

// Which key node an executive that starts during a mission flies to first: with the vehicle
// within acceptance_radius_m of key node 0 (take-off, or the cell a replan started from) node 1;
// else the end of the path segment nearest to the vehicle, the next one not yet flown. 0 for a
// path of one node.
int resume_key_node(std::span<const Vec2> key_nodes_m, Vec2 position_m, double acceptance_radius_m);

struct ExecutiveOutput {
  VelocityCommand command;
  Mode mode = Mode::idle;
  Reason reason = Reason::none;  // why holding (none otherwise)
  int subpath = 0;         // sub-paths completed before the current one (counts across replans)
  int key_node = 0;        // index of the local goal in the current path
  Vec2 local_goal_m;
  double clearance_m = 0.0;   // to the nearest known thing now (capped at IDWA's cap + reach)
  ThreatKind nearest_kind = ThreatKind::none;
  bool idwa_ran = false;
  IdwaCycleStats idwa;
  bool replan_requested = false;  // a new request was made this tick (see replan_request())
  // The transition this step took (state_machine.hpp): the event it was decided by, and the
  // table entry's name (static storage; "" before the first step).
  Event event = Event::clear;
  const char* transition = "";
};

// The executive's flight logic (paper section 5 and beyond): a state machine fed with inputs
// each control period, returning the command. No DDS, no allocation and no throwing in step(),
// set_path() or the threat reports once constructed.
class Executive {
 public:
  // map: the flight area (obstacles, boundary); config must validate() (asserted).
  Executive(const Map& map, const ExecutiveConfig& config);

  const ExecutiveConfig& config() const { return config_; }

  // A new global path, as the key nodes to fly (start first). Copied. Rejected (a StaticError,
  // counted) when empty, too long (out_of_range) or with non-finite points. Resets the progress
  // monitor and leaves holding-for-a-path. Never allocates, also when it rejects.
  Result<void, StaticError> set_path(std::span<const Vec2> key_nodes_m);
  // The mission planner could not give a new path: hold with Reason::no_path.
  void path_unavailable();
  // A path of a plan that answered request plan_id - 1 was flown (an executive restarted during
  // a mission learns where the numbering was): later requests number above it, and the replans
  // made before count toward max_replans.
  void continue_numbering(std::uint32_t plan_id);

  // A ground station's command. Ok when accepted, else a StaticError saying why not (counted):
  // the flight has ended or no path yet (precondition), a NEW_GOAL that is not finite, off the
  // map (out_of_range) or in an obstacle (invalid_argument; these messages start "goal_m "). ABORT ends the flight at the next step; HOLD holds (Reason::hold_commanded) until RESUME;
  // RESUME also asks again after a replan_unanswered hold; NEW_GOAL requests a path to the goal
  // (Reason::new_goal, not counted toward max_replans). Never allocates or throws.
  Result<void, StaticError> command(FlightCommandKind kind, Vec2 goal_m = {});

  // Threat reports, into the threat table this executive flies with (threats()) and its field.
  // Refused (counted in rejected_threats) with id < 0, a non-finite centre, a radius outside
  // (0, 1e6] m, or when the table (or the source's quota) is full. Reporting a known
  // (source, id) moves/resizes it. Two sources' threats of one id are two threats.
  ThreatApplied report_threat(std::uint32_t source, std::int32_t id, Vec2 center_m, double radius_m) noexcept;
  ThreatApplied withdraw_threat(std::uint32_t source, std::int32_t id) noexcept;
  // The one source of an offline flight (source 0): true when known now.
  bool report_popup(std::int32_t id, Vec2 center_m, double radius_m) {
    const ThreatApplied a = report_threat(0, id, center_m, radius_m);
    return a == ThreatApplied::added || a == ThreatApplied::moved;
  }
  void withdraw_popup(std::int32_t id) { withdraw_threat(0, id); }
  std::span<const KnownPopup> known_popups() const { return threats().known(); }
  // The threat table flown with: the executive's own (popup_capacity), or one lent to it.
  const ThreatTable& threats() const { return lent_ != nullptr ? *lent_ : own_threats_; }
  // From now on this executive flies with `table`, which its owner keeps across executives (a
  // service's missions, executive_run.hpp): the threats known in it now, in its order, are this
  // executive's, and every report and withdrawal goes into it. Its capacity must not exceed
  // popup_capacity (asserted). Replaces the own table's threats. No allocation.
  void use_threat_table(ThreatTable& table) noexcept;

  const ExecutiveOutput& step(const ExecutiveInputs& in);

  // Fleets: this vehicle's id (others with it are ignored) and the separation to keep from the
  // others (their disks' radius, > 0).
  void set_fleet(std::int32_t vehicle_id, double separation_m);
  std::int32_t vehicle_id() const { return vehicle_id_; }

  // The latest replan request (valid once one was made; its id increments per request).
  const ReplanRequest& replan_request() const { return request_; }
  int replans() const { return replans_; }
  const ExecutiveOutput& last() const { return out_; }
  const ExecutiveCounters& counters() const { return counters_; }
  // A run of several executives, one after the other (the DDS service's missions): this one
  // continues before's, whose run counters become this one's base. run_counters() is the base
  // plus this executive's own counters() and idwa().counters(). No allocation.
  void continue_run(const Executive& before);
  RunCounters run_counters() const;
  // What was wrong with the latest invalid state (counted in counters().invalid_states).
  const StateFault& last_state_fault() const { return last_state_fault_; }
  const StateLimits& state_limits() const { return state_limits_; }
  const Idwa& idwa() const { return idwa_; }
  ThreatField& field() { return field_; }
  std::span<const Vec2> path() const { return {path_.data(), static_cast<std::size_t>(path_len_)}; }

 private:
  // check_state() on the state, then its stamp (finite, not from the future).
  StateFault state_fault(const ExecutiveInputs& in) const;
  void request_replan(Reason why, const ExecutiveInputs& in);
  void ask(Reason why, Vec2 from_m, double now_s);
  // Holds that wait for nothing the executive does itself: they end with a path or a command.
  bool dead_end() const { return reason_ == Reason::no_path || reason_ == Reason::replan_limit || reason_ == Reason::replan_unanswered; }
  void hold(const ExecutiveInputs& in, bool state_ok);
  // Runs IDWA toward goal (its heading term toward final_goal with idwa.heading_to_goal) and
  // makes its decision this tick's command and status.
  void fly_to(const VehicleState& s, Vec2 goal, Vec2 final_goal, double v_cap_mps);
  void start_subpath(double now_s, Vec2 position_m);
  void stop_command(double dt_s);
  // The others of in.others as IDWA's moving disks (fixed storage, no allocation).
  void load_others(const ExecutiveInputs& in);
  // Fleets: the nearest other vehicle with an id below below_id, within range_m of p and ahead
  // (toward goal), or -1 (an index of disks_).
  int nearest_ahead(Vec2 p, Vec2 goal, double range_m, std::int32_t below_id) const;
  // Fleets: starts, keeps or ends giving way; true while giving way (the command is then
  // back_off()'s, away from give_way_from_).
  bool give_way(const ExecutiveInputs& in, Vec2 goal);
  void back_off(const ExecutiveInputs& in);
  // The steps of step(): the guards of the state and the path (sensed without acting), the
  // bookkeeping before the flight guards (resume, retries, sequencing, replan triggers), the
  // flying command (IDWA, whose verdict is a guard), and the chosen transition's action.
  void sense_state(const ExecutiveInputs& in, Guards& g, StateFault& fault) const;
  void advance(const ExecutiveInputs& in, Guards& g);
  void fly_on(const ExecutiveInputs& in, Guards& g);
  void act(const Transition& t, const ExecutiveInputs& in, const StateFault& fault);

  ExecutiveConfig config_;
  Map map_;  // NEW_GOAL's check
  ThreatField field_;
  Idwa idwa_;
  StateLimits state_limits_;
  StateFault last_state_fault_;
  std::vector<Vec2> path_;
  int path_len_ = 0;
  int target_ = 0;
  ThreatTable& table() { return lent_ != nullptr ? *lent_ : own_threats_; }
  ThreatTable own_threats_;
  ThreatTable* lent_ = nullptr;  // use_threat_table(): not owned
  Mode mode_ = Mode::idle;
  Reason reason_ = Reason::none;
  int subpath_ = 0;
  int replans_ = 0;
  bool awaiting_path_ = false;
  bool hold_commanded_ = false;
  bool abort_commanded_ = false;
  bool reask_ = false;           // RESUME after replan_unanswered: ask again at the next step
  bool pending_goal_ = false;    // a NEW_GOAL to ask for at the next step with a fresh state
  Vec2 goal_m_;
  bool paths_flown_ = false;     // a path was flown: later paths start where the vehicle is
  bool resume_pending_ = false;  // choose the first key node (resume_key_node) at the next fresh state
  bool have_hold_point_ = false;
  Vec2 hold_point_;
  double best_dist_ = 0.0;
  double best_time_ = 0.0;
  bool subpath_started_ = false;
  double stall_since_ = -1.0;
  Vec2 stall_anchor_;
  bool blind_ = false;
  VelocityCommand last_cmd_;
  ReplanRequest request_;
  ExecutiveOutput out_;
  ExecutiveCounters counters_;
  RunCounters run_base_;  // the executives this one continues (continue_run)
  std::int32_t vehicle_id_ = 0;
  double separation_m_ = kDefaultSeparationM;
  std::array<MovingDisk, kMaxMovingDisks> disks_{};
  std::array<std::int32_t, kMaxMovingDisks> disk_ids_{};
  int disk_count_ = 0;
  bool giving_way_ = false;
  std::int32_t give_way_to_ = 0;
  double give_way_since_ = 0.0;
  Vec2 give_way_from_;  // where the vehicle given way to is (while giving way)
};

}  // namespace hexnav::executive
