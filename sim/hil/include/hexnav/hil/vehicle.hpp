#pragma once

// The vehicle (docs/hil-sim.md#roles), the autopilot's place: takes the executive's
// VelocityCommands, flies them with the VehicleModel (common/vehicle.hpp) and writes its
// VehicleState. Called from the mission's one thread only.
//
// Which commands count depends on the clock: in lockstep only the command of the tick awaited
// (expect_tick) is kept, one of another tick is a late answer and is counted as ignored; in real
// time the newest is kept. A command with an out-of-range mode or reason is ignored and counted.
// Lockstep's hand-over (docs/dds.md#lockstep): the command reader is best effort, the state of a
// tick can be written again (resend_state, the same sample) and the executive answers a clock it
// has answered again with the same command: such a repeat of the last command kept is counted as
// a duplicate, never taken for a newer tick.

#include <cstdint>
#include <optional>

#include "hexnav/common/scenario.hpp"
#include "hexnav/common/vehicle.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/ros2.hpp"
#include "hexnav/hil/command.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/hil/topics.hpp"

namespace hexnav::hil {

// The command a VelocityCommand carries; nullopt when its mode or reason is not one we know.
std::optional<Command> command_of(const hexnav_msg_VelocityCommand& m);

// The simulated vehicle's limits (common true_vehicle_limits()), or `believed` when the scenario's
// true_vehicle: is bad (hexnav-sim refuses such a scenario, FILE:LINE, before anything starts).
VehicleLimits true_limits_or_believed(const Scenario& s, const VehicleLimits& believed);

class Vehicle {
 public:
  // Uses the options' vehicle_id, mode and withhold window; limits: the true vehicle's (the
  // scenario's uav: limits with its true_vehicle: applied).
  Vehicle(const SimTopics& topics, const SimOptions& options, const VehicleLimits& limits);
  // Who reads its VehicleState: every executive and observer (a lone vehicle, a real-time
  // fleet: reliable, in dds::vehicle_partition), or its own executive (a lockstep fleet: the
  // others have it in their clocks; dds::fleet_state_partition, best effort as the executive's
  // lockstep reader is, the hand-over sending a lost tick again; observers read it in "*").
  enum class StateReaders { everyone, own_executive };
  Vehicle(const SimTopics& topics, const SimOptions& options, const VehicleLimits& limits, StateReaders readers);

  void attach(dds::WaitSet& ws) const;
  // DDS has matched the command reader with a writer and the state writer with a reader (the
  // topics are volatile: a sample written before the match would be lost).
  bool connected() const { return commands_.matched() >= 1 && states_.matched() >= 1; }
  // A fleet's: every executive reads every vehicle's state (state readers >= executives).
  bool connected(int executives) const { return commands_.matched() >= 1 && states_.matched() >= executives; }

  // Lockstep: the command of tick k is awaited (-1: none; commands then are dropped uncounted).
  void expect_tick(long k);
  const std::optional<Command>& tick_command() const { return tick_command_; }
  // Real time: the newest command taken (samples come in the executive's order).
  const std::optional<Command>& newest_command() const { return newest_; }
  // Takes every waiting command of this vehicle.
  void take();

  // Writes the VehicleState at mission time t (seq 1, 2, ...) and returns its seq; inside the
  // --withhold-state window writes nothing, counts it and returns 0.
  std::uint64_t publish_state(double t);
  // Lockstep: the state of this tick again, the very sample (nothing when it was withheld).
  void resend_state();
  // The state written at this tick (nullptr: withheld), which a fleet's clocks carry to the others.
  const hexnav_msg_VehicleState* written_state() const { return state_written_ ? &last_state_ : nullptr; }

  void take_off(const VehicleState& initial) { model_.reset(initial); }
  // A fleet's vehicle that has left the sky (arrived, aborted, its time up): its state instance
  // disposed, so the other vehicles' executives no longer keep their separation from it.
  void land();
  const VehicleState& state() const { return model_.state(); }
  // The simulated vehicle the flight loop flies (sim/flight loop.hpp).
  VehicleModel& model() { return model_; }
  // Flies the rates for dt (clamped into the dynamic window by the model).
  void fly(const VelocityCommand& rates, double dt) { model_.step(rates, dt); }
  // The command-loss fail-safe's rates for the next dt (flight::failsafe_rates: the lowest speed
  // of the dynamic window and the turn rate nearest to straight, from the state flown).
  VelocityCommand failsafe_rates(double dt) const { return flight::failsafe_rates(model_, dt); }
  const VehicleLimits& limits() const { return model_.limits(); }
  // Real time: the reader's requested deadline expired since the last call (DDS deadline QoS).
  bool deadline_missed();
  long clamped_commands() const { return model_.clamped_commands(); }

  long ignored_commands() const { return ignored_; }
  // Lockstep: repeats of the last command kept (the executive's answer sent again).
  long duplicate_commands() const { return duplicates_; }
  // VelocityCommands taken, of any vehicle (kept, ignored or dropped): what has come in.
  unsigned long long commands_taken() const { return commands_.counts().valid; }
  long withheld_states() const { return withheld_; }
  // Bytes the state writer sent again on readers' NACKs (Cyclone's statistic; -1: unknown).
  long long state_rexmit_bytes() const { return states_.rexmit_bytes(); }

 private:
  const SimOptions& o_;
  dds::Reader<hexnav_msg_VelocityCommand> commands_;
  dds::Writer<hexnav_msg_VehicleState> states_;
  dds::Ros2Mirror<hexnav_msg_VehicleState> ros2_states_;  // --ros2-names
  VehicleModel model_;
  long awaiting_tick_ = -1;
  std::optional<Command> tick_command_;
  std::uint64_t kept_seq_ = 0;  // lockstep: seq of the last tick's command kept
  hexnav_msg_VehicleState last_state_{};
  bool state_written_ = false;   // this tick's state was written (not withheld)
  std::optional<Command> newest_;
  std::uint64_t state_seq_ = 0;
  long ignored_ = 0;
  long duplicates_ = 0;
  long withheld_ = 0;
};

}  // namespace hexnav::hil
