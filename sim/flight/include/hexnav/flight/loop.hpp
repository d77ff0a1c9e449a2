#pragma once

// The one flight loop (docs/flight.md#the-loop, docs/architecture.md#the-flight-loop): N vehicles
// (one, or a fleet's), each with its truth record, its vehicle model and its launch, flown tick by
// tick in simulated time. How a tick's commands come is the CommandSource's:
//
//   use                          source                        where
//   hexnav fly (one, fleet)      the executives in-process     flight.cpp InProcessSource
//   hexnav mission, lockstep     the executives over DDS       sim/hil clock.cpp (lockstep)
//   hexnav mission, real time    the executives over DDS       sim/hil clock.cpp (real time)
//
// Tick k at mission time t = k dt (a vehicle's own time tau = t - its launch tick's):
//   1. launch: a vehicle enters the sky at its launch tick; none left to fly ends the loop
//   2. source.publish(k, t): the tick's inputs (pop-ups due, and over DDS states and clocks)
//   3. source.commands(k, t): every airborne vehicle's command (or its fail-safe), false: the end
//   4. arrived or aborted (the command's mode): the vehicle leaves before moving (decided)
//   5. every airborne vehicle flies the period [t, t + dt]: its command, or the fail-safe's hold
//   6. the fleet's truth: every pair that flew, at the closest approach of their segments
// The fail-safe (the autopilot's own hold when its commands are lost) is flown here only: full
// braking within the limits, recorded as holding; the first new command ends it.
//
// Plain C++, no DDS, no threads: everything runs on the caller's thread.

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/mission_planner/planner.hpp"

namespace hexnav::flight {

// A command as the loop flies and records it: what the vehicle needs (the rates) and what the
// record and the sources need (tick, replan id, mode, sub-path, cycle time).
struct Command {
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;
  std::uint64_t tick = 0;
  VelocityCommand rates;  // before the first command: at rest
  executive::Mode mode = executive::Mode::idle;
  executive::Reason reason = executive::Reason::none;
  int subpath = 0;
  std::uint32_t plan_id = 0;
  std::uint32_t replan_request_id = 0;
  bool fallback = false;
  double cycle_us = 0.0;
};

// The command-loss fail-safe's rates for the next dt: the lowest speed of the dynamic window
// (full braking down to v_min) and the turn rate nearest to straight, from the state flown.
VelocityCommand failsafe_rates(const VehicleModel& model, double dt);

// One vehicle of the loop: its scenario (the mission's, or a fleet's vehicle_scenario), truth
// record, model, launch and the command it flies. The recorder keeps a reference to `scenario`:
// vehicles never move (the loop holds them by unique_ptr).
struct LoopVehicle {
  // fleet_index: the vehicle's index in a fleet scenario (none: the mission's one vehicle).
  // model: the simulated vehicle, owned by the use (in-process here, hil::Vehicle over DDS).
  LoopVehicle(const Scenario& mission, std::optional<std::size_t> fleet_index, const executive::ExecutiveConfig& config,
              double popup_guard_m, double hold_settle_s, VehicleModel& model);

  Scenario scenario;
  FlightRecorder rec;
  VehicleModel& model;
  std::size_t index = 0;   // in the loop
  int id = 0;              // the vehicle's id (a fleet's vehicles[i].id; 1 alone)
  double launch_s = 0.0;
  std::uint64_t seed = 0;  // its plans' seed

  // Launch state (FlightLoop::launch).
  long launch_tick = 0;
  long max_ticks = 0;
  bool launched = false;
  bool airborne = false;
  bool moved = false;  // flew the period of this tick
  Vec2 before;

  // The command flown this tick, and what the loop counted of the commands.
  Command cmd;
  bool failsafe = false;  // this tick: the fail-safe's hold, not cmd
  long commands = 0, fallbacks = 0;
  std::uint32_t replans = 0;  // the highest replan request id seen in its commands
  std::uint64_t give_ways = 0;  // its commands' turns into reason give_way (docs/executive.md#giving-way)
  executive::Mode end_mode = executive::Mode::idle;

  // The fail-safe's record: when the current hold began, whether the vehicle is down to its hold
  // speed yet.
  bool braking = false;
  bool held = false;
  double failsafe_since_s = 0.0;

  long local(long k) const { return k - launch_tick; }
  double tau(long k) const { return static_cast<double>(local(k)) * rec.period_s(); }
  // A new command flies from this tick on: counted, its cycle time recorded.
  void take(const Command& c);

 private:
  bool giving_way_ = false;
};

// How the loop gets a tick's commands (see the table above).
class CommandSource {
 public:
  virtual ~CommandSource() = default;
  // Set: the loop ends at the next tick, interrupted.
  virtual bool stopped() const { return false; }
  // The tick's inputs for every airborne vehicle: pop-ups due, and over DDS states and clocks.
  virtual void publish(long k, double t) = 0;
  // Every airborne vehicle's command of tick k (LoopVehicle::take, or failsafe set); false ends
  // the loop (FlightLoop::end says why; interrupted when stopped()).
  virtual bool commands(long k, double t) = 0;
  // The vehicle has left the sky (arrived, aborted, its time up, the terminal hold).
  virtual void landed(LoopVehicle&) {}
  // The vehicle is about to fly the period from mission time t (its command or the fail-safe).
  virtual void flying(const LoopVehicle&, double) {}
};

// Where two vehicles came closest (mission time).
struct ClosestApproach {
  int a = 0, b = 0;  // vehicle ids, a < b in scenario order
  double t_s = 0.0;
  double distance_m = std::numeric_limits<double>::infinity();
  Vec2 a_m, b_m;
};

// Closest approach of two straight segments flown over one period (a0->a1, b0->b1).
double closest_approach(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, double* u_out = nullptr);

class FlightLoop {
 public:
  using Log = std::function<void(const std::string&)>;
  // separation_m: a fleet's required separation (the truth's violations); log: the fail-safe's lines.
  explicit FlightLoop(double separation_m = 0.0, Log log = {});

  // Adds a vehicle (in scenario order); the loop owns it.
  LoopVehicle& add(std::unique_ptr<LoopVehicle> v);
  std::vector<std::unique_ptr<LoopVehicle>>& vehicles() { return vehicles_; }
  const std::vector<std::unique_ptr<LoopVehicle>>& vehicles() const { return vehicles_; }

  // The launch state, in one place: every vehicle's take-off state (its model reset to it), time
  // limit (max_time_s, docs/flight.md#termination) and launch tick; the record started. Needs
  // every recorder's plan. Returns the take-off states.
  std::vector<VehicleState> launch(double max_time_s);

  // Flies until every vehicle has left the sky, the time limits, or the source ends it.
  void run(CommandSource& source);

  // Ends the loop for a reason of the source's own ("executive not responding", ...).
  void end(std::string reason) { early_end_ = std::move(reason); }
  // "" when the flight ended by the record's rules; "interrupted" when the source was stopped.
  const std::string& early_end() const { return early_end_; }
  bool interrupted() const { return interrupted_; }
  // Until the last vehicle left the sky; with an early end, as long as the vehicles still in the
  // sky flew (mission time).
  double mission_time_s() const { return early_end_.empty() ? mission_end_ : std::max(mission_end_, flown_until_); }
  // Records the early end in every vehicle still airborne.
  void close();

  // The fleet's truth.
  double separation_m() const { return separation_m_; }
  double min_separation_m() const { return min_separation_m_; }
  int separation_violations() const { return separation_violations_; }
  std::vector<ClosestApproach> closest() const;  // per pair that flew together, nearest first
  // The fail-safe's per event simulated seconds from braking to the hold speed.
  const std::vector<double>& brake_s() const { return brake_s_; }
  double dt() const { return dt_; }

 private:
  void land(LoopVehicle& v, double end_t);
  void fly(LoopVehicle& v, long k, double t, CommandSource& source);
  void truth(double t);

  double separation_m_;
  Log log_;
  std::vector<std::unique_ptr<LoopVehicle>> vehicles_;
  double dt_ = 0.1;
  long end_tick_ = 0;
  double mission_end_ = 0.0;
  double flown_until_ = 0.0;
  std::string early_end_;
  bool interrupted_ = false;
  double min_separation_m_ = std::numeric_limits<double>::infinity();
  int separation_violations_ = 0;
  std::vector<ClosestApproach> pairs_;  // i < j, index i * n + j
  std::vector<bool> met_;
  std::vector<double> brake_s_;
};

// `hexnav fly`'s use of the loop (flight.cpp): the executives in-process, one per plan, the
// planner answering replans at once. fly() and fly_fleet() are its callers.
struct InProcessVehicle;
struct InProcessFlight {
  InProcessFlight();
  ~InProcessFlight();
  InProcessFlight(InProcessFlight&&) noexcept;
  std::unique_ptr<FlightLoop> loop;
  std::vector<std::unique_ptr<InProcessVehicle>> execs;  // by the loop's index
  std::optional<Error> error;                             // the options did not validate
  // The flight's cell graph (the scenario's map under its threats), built at its first replan
  // and kept for every later one of every vehicle (null: no replan); pop-ups never enter it.
  std::unique_ptr<const planner::CellGraph> graph;
  int graphs_built = 0;  // 0 or 1: what a test checks
  // Vehicle i's record completed (its executive's counters, wall time from wall_start).
  FlightResult finish(std::size_t i, std::chrono::steady_clock::time_point wall_start);
  std::uint64_t give_ways(std::size_t i) const;  // its executive's count
};
// plans: the initial plan of each vehicle (one: the scenario's; a fleet's: plan_fleet's, in order).
InProcessFlight fly_in_process(const Scenario& scenario, const FlightOptions& options, const Planner& planner,
                               const std::vector<Plan>& plans, bool fleet);

}  // namespace hexnav::flight
