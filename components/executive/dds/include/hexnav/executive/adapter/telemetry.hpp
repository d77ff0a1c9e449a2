#pragma once

// What the executive service reports about itself, as plain values: the run's counters and the
// snapshot the loop publishes after every tick (through a SeqLock, so any thread may read it:
// the supervisor logs from it, ExecutiveService::telemetry() returns it). No DDS here.

#include <cstdint>

#include "hexnav/executive/adapter/fixed_text.hpp"
#include "hexnav/executive/executive.hpp"

namespace hexnav::executive::adapter {

// Service-level counters (cumulative over the run, across missions).
struct ServiceCounters {
  std::uint64_t stale_ticks = 0;
  std::uint64_t rejected_states = 0;
  std::uint64_t rejected_paths = 0;
  std::uint64_t rejected_threats = 0;
  std::uint64_t rejected_missions = 0;
  std::uint64_t fallbacks = 0;
  std::uint64_t sync_timeouts = 0;
  std::uint64_t commands_accepted = 0;  // FlightCommands
  std::uint64_t commands_rejected = 0;
  std::uint64_t replan_retries = 0;     // the missions' (summed over the run)
  std::uint64_t replans_unanswered = 0;
};

// The answer to the latest FlightCommand taken (ExecutiveStatus.command_*).
struct CommandAck {
  std::uint64_t seq = 0;  // 0: none yet
  bool accepted = false;
  FixedText<128> reason;  // why rejected; empty when accepted
};

// Samples the loop took from its readers (valid or not, any vehicle): how a test or a log
// knows an input reached the loop without waiting for its effect.
struct InputCounts {
  std::uint64_t states = 0;
  std::uint64_t paths = 0;
  std::uint64_t threats = 0;
  std::uint64_t commands = 0;  // FlightCommands
  std::uint64_t repeats = 0;   // this vehicle's accepted state again, unchanged (lockstep's hand-over)
};

// A snapshot the loop publishes after every tick.
struct Telemetry {
  std::uint64_t ticks = 0;         // tick bodies run
  std::uint64_t commands = 0;      // VelocityCommands written
  std::uint64_t resent_commands = 0;  // lockstep: a tick's command written again (the simulator asked again)
  std::uint64_t statuses = 0;      // ExecutiveStatus handed to the publisher
  std::uint64_t mission_id = 0;
  std::uint32_t plan_id = 0;
  Mode mode = Mode::idle;
  Reason reason = Reason::none;
  double now_s = 0.0;
  double period_s = 0.1;           // the current mission's control period (0.1 s before one)
  int known_threats = 0;
  ServiceCounters counters;
  InputCounts taken;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_releases = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t write_errors = 0;  // DDS writes that failed (command, status, replan request)
  ErrorText last_error;
  ErrorText last_state_error;
  ErrorText last_path_error;
  ErrorText last_threat_error;
};

}  // namespace hexnav::executive::adapter
