#pragma once

// hexnav-sim: the hardware-in-the-loop simulator of the DDS flight system (docs/hil-sim.md,
// docs/dds.md#the-mission-step-by-step): its entry points and what it reports. One mission per
// run, four roles, each a unit of its own: ground_station.hpp, vehicle.hpp, sensors.hpp, and the
// clock (sim_clock.hpp on the wire, clock.hpp the lockstep and real-time loops), wired by
// mission.hpp over the FlightRecorder `hexnav fly` records with.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/hil/clock.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/rt/percentiles.hpp"

namespace hexnav::hil {

// What the simulator measured of the DDS side (summary.json "dds", docs/hil-sim.md#outputs).
struct DdsStats {
  ClockMode mode = ClockMode::lockstep;
  double speed = 0.0;             // real time only
  std::uint64_t mission_id = 0;
  std::uint32_t vehicle_id = 1;
  int domain = 0;
  long ticks = 0;                 // SimClock ticks written while running
  long commands = 0;              // VelocityCommands flown (lockstep: with the tick's number)
  long ignored_commands = 0;      // of another tick (late after a timeout) or another mission
  Percentiles latency_us;         // lockstep: wall time from writing tick k to receiving its command
  long step_timeouts = 0;         // lockstep: ticks whose command did not come in time
  long resends = 0;               // lockstep: ticks sent again while their command was overdue
  long copied = 0;                // lockstep: ticks written with copies at once (packet loss seen)
  long duplicate_commands = 0;    // lockstep: an answer the executive sent again (not flown twice)
  long plan_waits = 0;            // lockstep: replan answers waited for
  double plan_wait_ms = 0.0;      // lockstep: wall time spent waiting for them
  long withheld_states = 0;       // ticks without a VehicleState (--withhold-state)
  long threat_reports = 0;
  // Bytes the state and clock writers sent again because a reader NACKed them (lost packets
  // repaired; Cyclone's writer statistic "rexmit_bytes", -1: unknown).
  long long rexmit_bytes_state = -1;
  long long rexmit_bytes_clock = -1;
  // Real time: the simulator's own loop.
  Percentiles jitter_us;          // |wake-up - deadline|
  Percentiles work_us;            // wake-up to the end of the tick's work
  long overruns = 0;              // ticks whose work ran past the next deadline
  // Real time: the command-loss fail-safe (docs/hil-sim.md#command-loss-fail-safe).
  long failsafe_events = 0;
  long failsafe_ticks = 0;                 // periods the vehicle flew its own hold
  std::vector<double> failsafe_engage_ms;  // per event: wall ms from the last new command to braking
  std::vector<double> failsafe_brake_s;    // per event reaching it: simulated s from braking to the hold speed
  // The executive's last status (ExecutiveStatus) of this mission, when one came.
  bool have_status = false;
  std::uint64_t exec_sync_timeouts = 0;
  std::uint64_t exec_stale_ticks = 0;
  std::uint64_t exec_rejected_states = 0;
  std::uint64_t exec_rejected_threats = 0;
  std::uint64_t exec_rejected_paths = 0;
  bool exec_realtime_sched = false;
  // Secured: executive statuses of this mission's vehicles whose writer was not in the
  // vehicle's partition (another executive's key speaking for it): rejected by the ground station.
  std::uint64_t forged_statuses = 0;
};

// The fields a mission's statistics take from its clock's run (one vehicle and fleets alike):
// ticks, commands, latency, step timeouts, resends, plan waits, real time's loop, the fail-safe.
void add_clock_run(DdsStats& d, const ClockRun& run);

// How a run ended.
struct SimOutcome {
  int exit_code = 1;                         // 0 reached with no violation, 1 otherwise, 2 rejected
  std::string error;                         // why, when no flight was recorded (or why it ended early)
  std::optional<flight::FlightResult> result;  // the record, when the flight started
  DdsStats dds;
};

// Runs one mission over DDS: the scenario (already loaded and validated; sent as MissionRequest
// fields) with the executive configuration of its `uav:` overrides. Returns
// when the mission is over; writes no file. `stop` (may be null), when set, ends it early
// ("interrupted"). Throws hexnav::dds::DdsError when DDS cannot be set up.
SimOutcome run_mission(const SimOptions& options, const Scenario& scenario,
                       const executive::ExecutiveConfig& config, const Log& log, const std::atomic<bool>* stop = nullptr);

// summary.json's "dds" object (a JSON object text) and the summary's extra line.
std::string dds_json(const DdsStats& d);
std::string dds_text(const DdsStats& d);

// The whole of hexnav-sim after parsing (main.cpp): loads the scenario, runs the mission, prints
// the summary (hexnav fly's, plus the DDS line) and writes the outputs. The exit status.
int run_simulator(const SimOptions& options, const std::atomic<bool>* stop = nullptr);

}  // namespace hexnav::hil
