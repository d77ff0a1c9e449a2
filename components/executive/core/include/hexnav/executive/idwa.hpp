#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexnav/common/threat_field.hpp"
#include "hexnav/common/vehicle.hpp"

namespace hexnav::executive {

// How a rollout's clearance is measured (docs/executive.md#clearance).
enum class ClearanceMode : std::uint8_t {
  // One swept-segment query per `sweep_steps` prediction steps (the chord, less its sagitta),
  // skipped where the clearance at the vehicle already bounds it from below. The default.
  swept,
  // One point query per prediction step, no skipping: the straightforward reading of the paper,
  // kept for comparison (benchmarks, tests).
  per_point,
};
const char* to_string(ClearanceMode mode);

// IDWA parameters (paper section 4 and 6.3; docs/executive.md lists where each comes from).
// Default-constructed = the paper's values, plus hexnav's choices where the paper is silent.
struct IdwaConfig {
  // Evaluation weights of eq. 16: heading, clearance, speed.
  double heading_weight = 0.3;
  double clearance_weight = 0.2;
  double speed_weight = 0.5;
  // Prediction: 50 steps of 0.1 s (5 s).
  double predict_dt_s = 0.1;
  int predict_steps = 50;
  // The dynamic window spans what one control period of acceleration reaches (eq. 13).
  double control_period_s = 0.1;
  double speed_resolution_mps = 0.5;
  // Not in the paper: turn-rate sampling step, safety radius, clearance cap.
  double omega_resolution_radps = deg_to_rad(1.0);
  // A rollout that comes closer than this to an obstacle, the boundary or a pop-up is
  // rejected outright. Already inside it, a rollout may not get closer (less 1 m) and must end
  // farther out than the vehicle is now.
  double safety_radius_m = 100.0;
  // Clearance above this counts as this (eq. 16's dist term saturates): beyond it a threat
  // does not change the choice, and queries can stop looking.
  double clearance_cap_m = 300.0;
  ClearanceMode clearance_mode = ClearanceMode::swept;
  int sweep_steps = 10;  // 1 s: the chord is at most 2.2 m off the arc at full speed and turn rate
  // Eq. 14's braking limit (and so eq. 15's third set): a candidate faster than
  // sqrt(2 decel clearance) is rejected. false: plain DWA, the window of eq. 12-13 alone (for
  // the IDWA vs DWA comparison of docs/experiments.md; never for flight).
  bool braking_limit = true;
  // What eq. 16's heading term aims at: false (IDWA, paper section 4) the current key node of
  // the global path; true the mission's final goal, as the classic DWA the paper improves on
  // (for the IDWA vs DWA comparison of docs/experiments.md; never for flight). Only the heading
  // term changes: clearance, speed, the safety radius, eq. 14 and the executive's key-node
  // sequencing (sub-paths, replans, stall and progress timers) stay as they are.
  bool heading_to_goal = false;

  // The paper's values (same as default-constructed; named for the preset tables).
  static IdwaConfig paper() { return {}; }
  // Ok when usable, else an Error at the key and what is wrong (idwa_params() holds the rules).
  Result<void> validate() const;
};

// IDWA's parameter table (common/param_table.hpp; the executive's table includes it).
const params::Table<IdwaConfig>& idwa_params();

// Another vehicle of the fleet as IDWA sees it (docs/executive.md#fleets): a disk of radius_m
// (the fleet's separation) centred on the vehicle, moving straight at velocity_mps over the
// horizon.
struct MovingDisk {
  Vec2 position_m;
  Vec2 velocity_mps;
  double radius_m = 0.0;
};
// A fleet has at most 32 vehicles: a vehicle sees at most 31 others (fixed storage).
inline constexpr int kMaxMovingDisks = 31;

// Why a candidate (v, omega) was not scored.
enum class Rejection : std::uint8_t {
  none,           // admissible
  safety_radius,  // its rollout comes closer than safety_radius_m to something
  braking,        // v > sqrt(2 * decel * clearance) (eq. 14), except the window's lowest speed
  separation,     // its rollout comes closer to another vehicle's predicted position than the separation
  right_of_way,   // it would pass a conflicting vehicle on the wrong side (keep right), though safe
};

// One sampled velocity and how it fared.
struct Candidate {
  double v_mps = 0.0;
  double omega_radps = 0.0;
  Rejection rejection = Rejection::none;
  double clearance_m = 0.0;  // smallest predicted clearance, capped (a lower bound in swept mode)
  double heading = 0.0;      // pi - |angle from end pose to goal|, in [0, pi]
  double score = 0.0;        // eq. 16 over the normalised terms (eq. 17); 0 when rejected
};

// What one cycle did.
struct IdwaCycleStats {
  int candidates = 0;
  int admissible = 0;
  int rejected_safety = 0;
  int rejected_braking = 0;
  int rejected_separation = 0;
  int rejected_right_of_way = 0;  // before the rule was waived (nothing else admissible)
  int queries = 0;  // FCL queries made
  bool fallback = false;
};

struct IdwaDecision {
  VelocityCommand command;
  bool fallback = false;          // nothing was admissible: the safe fallback was commanded
  bool escaping = false;          // the vehicle was inside a pop-up: the fastest way out (docs/executive.md#incursions)
  int best = -1;                  // index into candidates(), -1 on fallback
  double predicted_clearance_m = 0.0;  // of the chosen rollout (capped)
  Proximity nearest;              // nearest thing to the vehicle now, within cap + reach
  // Fleets: the nearest other vehicle's distance now (+inf with none), and whether the fallback
  // was forced by the separation (some candidates were rejected only for it).
  double nearest_vehicle_m = std::numeric_limits<double>::infinity();
  bool separation_hold = false;
  bool right_of_way_waived = false;  // every safe candidate broke the keep-right rule: it was waived this cycle
  IdwaCycleStats stats;
};

// Cumulative counters since construction (or reset_counters()).
struct IdwaCounters {
  std::uint64_t cycles = 0;
  std::uint64_t fallbacks = 0;
  std::uint64_t candidates = 0;
  std::uint64_t rejected_safety = 0;
  std::uint64_t rejected_braking = 0;
  std::uint64_t queries = 0;
  std::uint64_t escapes = 0;  // cycles spent leaving a pop-up the vehicle was inside
  std::uint64_t rejected_separation = 0;
  std::uint64_t separation_holds = 0;
  IdwaCounters& operator+=(const IdwaCounters& o);
};

// The dynamic window of eq. 12-13 (common/vehicle.hpp: the vehicle model clamps into the same).
using Window = DynamicWindow;

// The improved dynamic window planner (section 4). All buffers are sized at construction, so
// step() makes no heap allocation; it does not throw.
class Idwa {
 public:
  // config and limits must validate() (asserted; validate at start-up and report).
  Idwa(const IdwaConfig& config, const VehicleLimits& limits);

  const IdwaConfig& config() const { return config_; }
  const VehicleLimits& limits() const { return limits_; }

  // Eq. 12 intersected with eq. 13 from the state's current rates, over one control period.
  Window window(const VehicleState& s) const { return dynamic_window(limits_, s, config_.control_period_s); }

  // One cycle: sample the window, roll every candidate out over the horizon, reject those that
  // breach the safety radius or cannot brake in their clearance, score the rest (eq. 16-17) and
  // return the best; when none is admissible, the fallback (docs/executive.md#fallback).
  // v_cap_mps lowers the window's top speed (holding uses v_min): the window's lowest speed
  // always stays. Inside a pop-up (one appeared on top of the vehicle) the cycle escapes
  // instead: the whole window, local goal and cap ignored, scored by how far out of the disk
  // each rollout ends, terrain still kept at the safety radius (docs/executive.md#incursions).
  const IdwaDecision& step(const VehicleState& s, Vec2 local_goal_m, ThreatField& field,
                           double v_cap_mps = std::numeric_limits<double>::infinity());
  // The same cycle with the heading target chosen by config().heading_to_goal: the heading term
  // aims at key_node_m (IDWA), or at goal_m (classic DWA). The executive's flying cycles call this.
  const IdwaDecision& step(const VehicleState& s, Vec2 key_node_m, Vec2 goal_m, ThreatField& field,
                           double v_cap_mps = std::numeric_limits<double>::infinity()) {
    return step(s, config_.heading_to_goal ? goal_m : key_node_m, field, v_cap_mps);
  }

  // The last cycle's candidates, in sampling order (speed-major).
  std::span<const Candidate> candidates() const { return {candidates_.data(), static_cast<std::size_t>(count_)}; }
  // The predicted positions (predict_steps of them) of the chosen rollout, or of the fallback.
  std::span<const Vec2> best_rollout() const { return {best_rollout_.data(), static_cast<std::size_t>(config_.predict_steps)}; }
  const IdwaDecision& last() const { return decision_; }
  const IdwaCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = {}; }

  // The other vehicles for the next step() calls (copied; beyond kMaxMovingDisks they are
  // dropped and the count says how many were kept). Empty: a lone vehicle, IDWA exactly as the
  // paper's. Never allocates.
  int set_moving_disks(std::span<const MovingDisk> disks);
  std::span<const MovingDisk> moving_disks() const { return {movers_.data(), static_cast<std::size_t>(mover_count_)}; }

  // Capacity: the largest number of candidates a window can hold with this config.
  int max_candidates() const { return static_cast<int>(candidates_.size()); }

 private:
  // Predicts (v, omega) from s into rollout_[0..predict_steps] (rollout_[0] = s).
  void roll_out(const VehicleState& s, double v, double omega);
  // The clearance (capped, >= 0) of rollout_ and whether it breached the safety threshold;
  // d0 is the clearance at the vehicle.
  double rollout_clearance(double v, double omega, double d0, ThreatField& field, int& queries, bool& breach);
  // The end of every cycle: the best candidate's command or the fallback, rollout, counters.
  const IdwaDecision& finish_cycle(const VehicleState& s, int queries);
  // The escape cycle of step() when the vehicle is inside the pop-up centred at centre_m.
  void escape(const VehicleState& s, const Window& w, Vec2 centre_m, ThreatField& field, int& queries);
  // The swept mode of rollout_clearance: lowers `clearance`, sets `breach` below `threshold`.
  void swept_clearance(double v, double omega, double d0, ThreatField& field, int& queries, double threshold,
                       double& clearance, bool& breach);

  // The separation part of a rollout's clearance: the smallest distance, over the horizon, from
  // rollout_ to each relevant moving disk's predicted edge (capped); breach when it comes closer
  // to one than its radius (or, already inside, closer than now less the tolerance).
  double separation_clearance(bool& breach) const;
  // The keep-right rule: true when rollout_ ends left of the line of sight to a conflicting
  // vehicle (docs/executive.md#fleets).
  bool wrong_side(Vec2 from_m) const;
  // Picks the disks that can matter this cycle (within cap + reaches) into active_.
  void select_movers(const VehicleState& s, double reach_m);

  IdwaConfig config_;
  VehicleLimits limits_;
  std::array<MovingDisk, kMaxMovingDisks> movers_{};
  int mover_count_ = 0;
  struct ActiveDisk {
    MovingDisk disk;
    double d0_m = 0.0;       // distance now
    double threshold_m = 0;  // a rollout closer than this is rejected
    bool conflict = false;   // on the current course it comes within 2 radii: keep right of it
  };
  std::array<ActiveDisk, kMaxMovingDisks> active_{};
  int active_count_ = 0;
  std::vector<Candidate> candidates_;
  std::vector<Vec2> rollout_;
  std::vector<Vec2> best_rollout_;
  int count_ = 0;
  IdwaDecision decision_;
  IdwaCounters counters_;
};

}  // namespace hexnav::executive
