#pragma once

// hexnav-sim's command line (docs/hil-sim.md#command-line).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/common/param_table.hpp"
#include "hexnav/dds/qos.hpp"
#include "hexnav/log/log.hpp"

namespace hexnav::hil {

enum class ClockMode : std::uint8_t { lockstep, realtime };
enum class Algorithm : std::uint8_t { icaco, caco, exact };
const char* to_string(ClockMode mode);
const char* to_string(Algorithm algo);

// Progress lines (stderr unless --quiet); tests pass their own.
using Log = std::function<void(const std::string&)>;

// Each number's range, unit and meaning is in sim_params() (below), which validate(), the
// command line and the docs/hil-sim.md#command-line table come from.
struct SimOptions {
  std::filesystem::path scenario;
  std::uint64_t seed = 1;
  std::filesystem::path out = "out/mission";
  ClockMode mode = ClockMode::lockstep;
  double speed = 1.0;              // real time: simulated seconds per wall second
  int domain = 0;                  // DDS domain id
  std::uint32_t vehicle_id = 1;
  std::uint32_t source_id = 1;     // ThreatReport.source_id of the pop-ups it reports (> 0)
  std::uint64_t mission_id = 0;    // 0: derive one from the time and the pid
  Algorithm algo = Algorithm::icaco;
  // MissionRequest.replan_deadline_ms: 0 the planner's --replan-deadline-ms, > 0 this many ms
  // for each replan of the mission, < 0 none (docs/mission-planner.md#anytime-replans).
  double replan_deadline_ms = 0.0;
  double step_timeout_s = 5.0;     // wall: lockstep wait for a tick's command
  double plan_timeout_s = 120.0;   // wall: lockstep wait for a replan answer
  double start_timeout_s = 60.0;   // wall: wait for the initial plan, then for the executive
  double max_time_s = 0.0;         // simulated; 0: the automatic time limit (as hexnav fly)
  double popup_guard_m = 0.0;      // > 0: defer pop-ups near the vehicle (as hexnav fly --popup-guard)
  // Real time: the autopilot's command-loss fail-safe (docs/hil-sim.md#command-loss-fail-safe):
  // no new VelocityCommand for this long (simulated s; the reader's DDS deadline is this / speed
  // wall) and the vehicle brakes to a hold within its limits until commands return.
  double command_deadline_s = dds::profile::kCommandDeadlineSimS;
  // Real time: also request it as the velocity_command reader's DDS deadline QoS (the default;
  // the executive offers it by default too); off (--no-deadline-qos), the wall-clock check alone
  // engages it. A command writer offering no deadline matches only a reader with it off.
  bool deadline_qos = true;
  // Also publish VehicleState under ROS 2's conventions: rt/hexnav/vehicle_state, keyless
  // hexnav_msgs::msg::dds_::VehicleState_ (docs/dds.md#ros-2-names).
  bool ros2_names = false;
  // Fault injection: no VehicleState in [from, to) simulated seconds, SimClock.state_seq = 0.
  std::optional<double> withhold_from_s;
  std::optional<double> withhold_to_s;
  std::string security;            // --security DIR (or $HEXNAV_SECURITY_DIR): the role's credentials
  bool plain = false;              // --plain: without DDS Security (else refused without credentials)
  bool quiet = false;              // no progress lines on stderr (the summary is still printed)
  bool progress = false;           // --progress: a self-overwriting status line, when stderr is a terminal
  log::Options log;                // --log-level, --log-sink (hexnav_log); --quiet: warnings and errors only
  // Tests create the DDS domain themselves (Domain(id, xml)); the service opens it (open_domain).
  bool open_domain = true;

  bool withholds(double t_s) const {
    return withhold_from_s && withhold_to_s && t_s + 1e-9 >= *withhold_from_s && t_s + 1e-9 < *withhold_to_s;
  }
  // Ok when usable, else an Error at the field and what is wrong (sim_params()).
  Result<void> validate() const;
};

// The simulator's parameter table (common/param_table.hpp): the numeric options' ranges, their
// flags and help, SimOptions::validate(), and the generated docs/hil-sim.md#command-line table
// (`hexnav params sim --markdown`).
const params::Table<SimOptions>& sim_params();

// What parsing the command line came to: options to run, or an exit status with what was
// printed (help on stdout, errors on stderr).
struct ParsedArgs {
  std::optional<SimOptions> options;
  int exit_code = 0;
  std::string out;
  std::string err;
};
ParsedArgs parse_args(const std::vector<std::string>& args);

// A mission id for this run: from the wall clock and the pid, > 0, below 2^53 (exact in JSON).
std::uint64_t derive_mission_id();

}  // namespace hexnav::hil
