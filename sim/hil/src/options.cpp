#include "hexnav/hil/options.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_cli.hpp"

namespace hexnav::hil {

const char* to_string(ClockMode mode) { return mode == ClockMode::lockstep ? "lockstep" : "realtime"; }

const char* to_string(Algorithm algo) {
  switch (algo) {
    case Algorithm::icaco: return "icaco";
    case Algorithm::caco: return "caco";
    case Algorithm::exact: return "exact";
  }
  return "?";
}

std::uint64_t derive_mission_id() {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::uint64_t id = ((static_cast<std::uint64_t>(ms) & 0xFF'FFFF'FFFFull) << 12) ^ (static_cast<std::uint64_t>(::getpid()) & 0xFFFull);
  return id == 0 ? 1 : id;
}

namespace {

bool parse_window(const std::string& text, double& from, double& to) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return false;
  try {
    std::size_t n1 = 0, n2 = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    from = std::stod(a, &n1);
    to = std::stod(b, &n2);
    if (n1 != a.size() || n2 != b.size()) return false;
  } catch (const std::exception&) {
    return false;
  }
  return std::isfinite(from) && std::isfinite(to) && from >= 0 && to > from;
}

}  // namespace

ParsedArgs parse_args(const std::vector<std::string>& args) {
  SimOptions o;
  std::string withhold;
  std::string algo = "icaco";
  bool lockstep = false;
  bool realtime = false;
  CLI::App app{"hexnav-sim: the hardware-in-the-loop simulator of the DDS flight system (docs/hil-sim.md).\n"
               "Ground station, vehicle, pop-up sensors and clock for one mission; records it like hexnav fly.",
               "hexnav-sim"};
  app.add_option("SCENARIO", o.scenario, "Scenario YAML file (docs/scenarios.md)")->required();
  app.add_option("--seed", o.seed, "Seed of the initial plan (replan k uses seed + k)")->capture_default_str();
  app.add_option("--out", o.out, "Output directory")->capture_default_str();
  auto* ls = app.add_flag("--lockstep", lockstep, "The simulator is the clock: one tick per executive command (default)");
  auto* rt = app.add_flag("--realtime", realtime, "Own CLOCK_MONOTONIC deadlines at control_period_s / speed");
  ls->excludes(rt);
  auto* speed = app.add_option("--speed", o.speed, "Real time: simulated seconds per wall second, (0, 1000]")
                    ->check(CLI::Range(1e-3, 1000.0))
                    ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 230))->capture_default_str();
  app.add_option("--vehicle-id", o.vehicle_id, "Vehicle id (the key of the per-vehicle topics)")->capture_default_str();
  app.add_option("--source-id", o.source_id,
                 "Source id of the threats it reports, > 0 (ThreatReport.source_id: several sources on one domain never collide)")
      ->check(CLI::Range(std::uint32_t{1}, std::numeric_limits<std::uint32_t>::max()))
      ->capture_default_str();
  app.add_option("--mission-id", o.mission_id, "Mission id, > 0 (default: from the time and the pid)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 53));
  app.add_option("--algo", algo, "Global planner the mission asks for: icaco | caco | exact")
      ->check(CLI::IsMember({"icaco", "caco", "exact"}))
      ->capture_default_str();
  app.add_option("--replan-deadline-ms", o.replan_deadline_ms,
                 "Wall-clock budget of each replan of the mission, ms (MissionRequest.replan_deadline_ms): 0 the "
                 "planner's own --replan-deadline-ms, -1 none, else (0, 3.6e6]")
      ->check(params::cli_check(params::Range::closed(-1.0, 3.6e6), "ms"))
      ->capture_default_str();
  app.add_option("--step-timeout", o.step_timeout_s, "Lockstep: wall seconds to wait for a tick's command")
      ->check(CLI::Range(1e-3, 3600.0))
      ->capture_default_str();
  app.add_option("--plan-timeout", o.plan_timeout_s, "Lockstep: wall seconds to wait for a replan answer")
      ->check(CLI::Range(1e-3, 86400.0))
      ->capture_default_str();
  app.add_option("--start-timeout", o.start_timeout_s, "Wall seconds to wait for the initial plan, then for the executive")
      ->check(CLI::Range(1e-3, 86400.0))
      ->capture_default_str();
  app.add_option("--popup-guard", o.popup_guard_m,
                 "Defer a pop-up while the vehicle is within its radius plus this many metres (default 0: off, "
                 "as hexnav fly)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--max-time", o.max_time_s, "Stop after this many simulated seconds (default: automatic, as hexnav fly)")
      ->check(CLI::Range(1.0, 1e7));
  app.add_option("--command-deadline", o.command_deadline_s,
                 "Real time: simulated seconds without a new command before the vehicle brakes to a hold (the DDS deadline is this / speed)")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  app.add_flag("--deadline-qos,!--no-deadline-qos", o.deadline_qos,
               "Real time: also request the command deadline as DDS deadline QoS (the default; off: the wall-clock check "
               "alone, matching an executive with --no-deadline-qos too)");
  app.add_flag("--ros2-names", o.ros2_names,
               "Also publish VehicleState for ROS 2: topic rt/hexnav/vehicle_state, keyless type hexnav_msgs::msg::dds_::VehicleState_ (ros2/hexnav_msgs; docs/dds.md#ros-2-names)");
  app.add_option("--withhold-state", withhold, "Fault injection: no VehicleState in [FROM, TO) simulated seconds (FROM:TO)");
  app.add_option("--security", o.security,
                 "DDS Security: this role's credentials directory (deploy/security/make-credentials.sh; default $HEXNAV_SECURITY_DIR; "
                 "neither: refused unless --plain)");
  app.add_flag("--plain", o.plain, "Run without DDS Security (as HEXNAV_PLAIN=1 does); without it and without credentials the simulator refuses to start");
  app.add_flag("--field-form", o.field_form, "Send the map as MissionRequest fields instead of the scenario's YAML text");
  app.add_flag("--quiet", o.quiet, "No progress lines on stderr (warnings and errors still)");
  app.add_flag("--progress", o.progress,
               "While flying, one self-overwriting line on stderr (simulated time, distance to the goal, wall-clock ETA); "
               "only when stderr is a terminal");
  log::add_cli_options(app, o.log);

  ParsedArgs r;
  std::ostringstream out, err;
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
    if (!realtime && speed->count() > 0) throw CLI::ValidationError("--speed", "needs --realtime");
    if (!withhold.empty()) {
      double from = 0, to = 0;
      if (!parse_window(withhold, from, to))
        throw CLI::ValidationError("--withhold-state", "must be FROM:TO simulated seconds with 0 <= FROM < TO, got '" + withhold + "'");
      o.withhold_from_s = from;
      o.withhold_to_s = to;
    }
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    r.exit_code = code == 0 ? 0 : 2;
    r.out = out.str();
    r.err = err.str();
    return r;
  }
  o.mode = realtime ? ClockMode::realtime : ClockMode::lockstep;
  o.algo = algo == "caco" ? Algorithm::caco : algo == "exact" ? Algorithm::exact : Algorithm::icaco;
  r.options = o;
  return r;
}

}  // namespace hexnav::hil
