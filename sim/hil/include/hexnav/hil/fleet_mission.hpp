#pragma once

// A fleet mission of the simulator (docs/hil-sim.md#fleets): every vehicle of a `vehicles:`
// scenario flown by one simulator over DDS, each with its own executive (hexnav-executive
// --vehicle-id ID). Per vehicle: a ground station (its MissionRequest, answers, requests and
// status), a vehicle (its commands in, its VehicleState out), a clock writer (its SimClock) and a
// FlightRecorder, all on the per-vehicle instances of the topics (keyed by vehicle_id); one sensors
// role for the pop-ups (one ThreatReport per threat, seen by every executive); the fleet's truth
// (separation) as `hexnav fly` keeps it.
//
// The flight is the one flight loop's (sim/flight loop.hpp) with N vehicles, as `hexnav fly`'s
// fleet flies it, its commands from the clock (clock.hpp) over this mission's ClockedFlight.
// Lockstep: at tick k every airborne vehicle's state is written, then its clock naming the states
// of the others in the sky; the clock waits for every airborne vehicle's command of the tick and
// for the planner's answer to any replan request among them, and the loop flies them all, so the
// trajectories are hexnav fly's. A vehicle whose executive is lost (its command missing while the
// others' came) flies its fail-safe hold and the others fly on. A vehicle that leaves the sky
// (arrived, aborted, its time up) has its state instance disposed. Real time: every vehicle flies
// the newest command of its executive at the simulator's own period, with the command-loss
// fail-safe per vehicle.

#include <atomic>
#include <optional>
#include <string>

#include "hexnav/flight/fleet.hpp"
#include "hexnav/hil/simulator.hpp"

namespace hexnav::hil {

struct FleetOutcome {
  int exit_code = 1;  // 0 every vehicle reached, no violation, no separation violation; 1 otherwise; 2 rejected
  std::string error;  // why, when no flight was recorded (or why it ended early)
  std::optional<flight::FleetResult> result;
  DdsStats dds;       // summed over the vehicles (latency: per tick, all commands in)
};

// Runs a fleet mission (scenario.is_fleet(); sent as every vehicle's MissionRequest, its fields
// with that vehicle's id, start and goal, every member and one mission id). Returns when every vehicle has left
// the sky; writes no file. Throws hexnav::dds::DdsError when DDS cannot be set up.
FleetOutcome run_fleet_mission(const SimOptions& options, const Scenario& scenario,
                               const executive::ExecutiveConfig& config, const Log& log, const std::atomic<bool>* stop = nullptr);

}  // namespace hexnav::hil
