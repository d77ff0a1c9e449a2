#include "hexnav/hil/options.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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

const params::Table<SimOptions>& sim_params() {
  using O = SimOptions;
  using params::Range;
  static const params::Table<O> table = [] {
    params::Table<O> t("sim");
    // hexnav-sim took [1e-3, 1000] (its check), its help said (0, 1000]: the check holds.
    t.add("speed", "", &O::speed, Range::closed(dds::profile::kMinSpeed, dds::profile::kMaxSpeed), "ours",
          "real time only (an error without --realtime): simulated seconds per wall second")
        .flag("--speed");
    t.add("domain", "", &O::domain, Range::closed(0, 230), "Cyclone", "DDS domain id").flag("--domain");
    t.add("vehicle_id", "", &O::vehicle_id, Range::closed(0, 4294967295.0), "ours",
          "vehicle id (the key of the per-vehicle topics)")
        .flag("--vehicle-id");
    t.add("source_id", "", &O::source_id, Range::closed(1, 4294967295.0), "ours",
          "ThreatReport.source_id of the pop-ups it reports: threats are keyed by (source, id), so sources on one domain "
          "with different ids never overwrite or dispose each other's threats")
        .flag("--source-id");
    t.add("mission_id", "", &O::mission_id, Range::closed(1, 9007199254740992.0).or_off(0, "from the time and the pid"), "ours",
          "MissionRequest.mission_id (below 2^53: exact in JSON)")
        .flag("--mission-id")
        .flag_without_off();
    t.add("replan_deadline_ms", "ms", &O::replan_deadline_ms, Range::closed(-1, 3.6e6), "ours",
          "MissionRequest.replan_deadline_ms, the wall-clock budget of each replan of the mission: 0 the planner's own "
          "--replan-deadline-ms, < 0 none, else this")
        .flag("--replan-deadline-ms");
    t.add("step_timeout_s", "s", &O::step_timeout_s, Range::closed(1e-3, 3600), "ours",
          "wall: lockstep, the wait for a tick's command; real time, the longest time without a new command")
        .flag("--step-timeout");
    t.add("plan_timeout_s", "s", &O::plan_timeout_s, Range::closed(1e-3, 86400), "ours", "wall: lockstep, the wait for a replan answer")
        .flag("--plan-timeout");
    t.add("start_timeout_s", "s", &O::start_timeout_s, Range::closed(1e-3, 86400), "ours",
          "wall: the wait for the initial plan, then for the executive")
        .flag("--start-timeout");
    t.add("max_time_s", "s", &O::max_time_s, Range::closed(1, 1e7).or_off(0, "automatic, as hexnav fly"), "ours",
          "simulated: stop after this long (replaces the time limit)")
        .flag("--max-time")
        .flag_without_off();
    t.add("popup_guard_m", "m", &O::popup_guard_m, Range::closed(0, 1e6), "ours",
          "defer a due pop-up while the vehicle is within its radius plus this (0: off, as hexnav fly)")
        .flag("--popup-guard");
    t.add("command_deadline_s", "s", &O::command_deadline_s,
          Range::closed(dds::profile::kMinCommandDeadlineSimS, dds::profile::kMaxCommandDeadlineSimS), "ours (3 periods)",
          "real time: simulated seconds without a new command before the vehicle brakes to a hold (with the deadline QoS, its "
          "DDS deadline is this / speed, at least the executive's --command-deadline)")
        .flag("--command-deadline");
    return t;
  }();
  return table;
}

Result<void> SimOptions::validate() const { return sim_params().validate(*this); }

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
  // The numeric options (--speed, --domain, the ids, the timeouts, --command-deadline, ...):
  // their ranges, defaults and help from the simulator's table (sim_params()).
  params::add_cli_options(app, sim_params(), o);
  app.add_option("--algo", algo, "Global planner the mission asks for: icaco | caco | exact")
      ->check(CLI::IsMember({"icaco", "caco", "exact"}))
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
    if (!realtime && app.get_option("--speed")->count() > 0) throw CLI::ValidationError("--speed", "needs --realtime");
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
