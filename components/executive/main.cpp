// hexnav-executive: the onboard executive service (docs/executive.md#the-dds-service-hexnav-executive).
// Exit status: 0 after SIGINT/SIGTERM or --exit-after, 1 when DDS fails, 2 on a bad command line.

#include <exception>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <string>

#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_cli.hpp"
#include "hexnav/common/stop_signals.hpp"

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/log/log.hpp"
#include "hexnav/executive/adapter/service.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDds = 1;
constexpr int kExitUsage = 2;

using hexnav::executive::adapter::ExecutiveService;
using hexnav::executive::adapter::LoopKind;
using hexnav::executive::adapter::ServiceOptions;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hexnav-executive: the onboard executive (IDWA at the control period) on DDS. See docs/executive.md."};
  ServiceOptions o;
  bool lockstep = false;
  bool realtime = false;
  bool no_mlock = false;
  std::string security;
  // The numeric options (--domain, --speed, --command-deadline, --status-hz, the threat
  // limits, ...): their ranges, defaults and help from the service's table (service_params()).
  const auto& table = hexnav::executive::adapter::service_params();
  hexnav::params::add_cli_options(app, table, o);
  hexnav::params::add_cli_option(app, table, "command_seq_window", o.command_seq_window);
  auto* ls = app.add_flag("--lockstep", lockstep, "step once per SimClock tick (the simulator is the clock)");
  auto* rt = app.add_flag("--realtime", realtime, "run on CLOCK_MONOTONIC deadlines (the default)");
  ls->excludes(rt);
  app.add_flag("--deadline-qos,!--no-deadline-qos", o.deadline_qos,
               "real time: offer --command-deadline as the VelocityCommand writer's DDS deadline QoS (the default; a vehicle "
               "requesting one matches only such a writer)");
  app.add_flag("--ros2-names", o.ros2_names,
               "also publish ExecutiveStatus for ROS 2: topic rt/hexnav/executive_status, keyless type hexnav_msgs::msg::dds_::ExecutiveStatus_ (ros2/hexnav_msgs; docs/dds.md#ros-2-names)");
  bool plain = false;
  app.add_option("--security", security,
                 "DDS Security: this role's credentials directory (deploy/security/make-credentials.sh; default $HEXNAV_SECURITY_DIR; "
                 "neither: refused unless --plain)");
  app.add_flag("--plain", plain, "run without DDS Security (as HEXNAV_PLAIN=1 does); without it and without credentials the service refuses to start");
  app.add_flag("--no-mlock", no_mlock, "do not lock memory (mlockall)");
  app.add_option("--stats-json", o.stats_json, "write the run's loop timing and counters here on exit");
  hexnav::log::Options log_options;
  hexnav::log::add_cli_options(app, log_options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  // Every line of this process (main's and the supervisor's, never the loop's) through it.
  hexnav::log::setup(log_options);
  const auto log = hexnav::log::logger("hexnav-executive");
  o.loop = lockstep ? LoopKind::lockstep : LoopKind::realtime;
  o.lock_memory = !no_mlock;
  if (const hexnav::Result<void> ok = o.validate(); !ok.ok()) {
    log->error("{}", ok.error().to_string());
    return kExitUsage;
  }
  if (!o.stats_json.empty()) {
    std::ofstream probe(o.stats_json, std::ios::app);
    if (!probe) {
      log->error("--stats-json: cannot write {}", o.stats_json);
      return kExitUsage;
    }
  }

  // Told to be secure and unable to: refuse to start, naming the file and the fault.
  const hexnav::Result<std::string> security_banner = hexnav::dds::setup_security(security, plain, {"executive-" + std::to_string(o.vehicle_id)});
  if (!security_banner) {
    log->error("{}", security_banner.error().to_string());
    return kExitUsage;
  }
  log->info("{}", *security_banner);

  // SIGINT/SIGTERM are taken synchronously (below), blocked in every thread: DDS's and the
  // service's threads never run a handler.
  const hexnav::StopSignals stop_signals;

  std::optional<hexnav::dds::Domain> dom;
  std::optional<ExecutiveService> service;
  try {
    dom = hexnav::dds::open_domain(o.domain);
    service.emplace(o);
  } catch (const std::exception& e) {
    if (hexnav::dds::is_security_refusal(e)) {
      log->error("{}", hexnav::dds::security_refusal(e));
      return kExitUsage;
    }
    log->error("DDS set-up failed: {}", e.what());
    return kExitDds;
  }

  int signal_seen = 0;
  const auto interrupted = [&] {
    const int s = stop_signals.wait(0.1);
    if (s > 0) signal_seen = s;
    return s > 0;
  };
  try {
    service->start();
  } catch (const std::exception& e) {
    log->error("could not start: {}", e.what());
    return kExitDds;
  }
  const std::string pacing =
      o.loop == LoopKind::lockstep
          ? fmt::format("one tick per SimClock tick (sync wait {:g} s)", o.sync_timeout_s)
          : fmt::format("CLOCK_MONOTONIC deadlines every {:g} ms (speed {:g})", 1e3 * service->period_s() / o.speed, o.speed);
  const std::string exit_note = o.exit_after_s > 0 ? fmt::format(", exits after {:g} s", o.exit_after_s) : std::string();
  log->info("domain {}, vehicle {}, DDS config {}", o.domain, o.vehicle_id, hexnav::dds::config_description());
  log->info("loop {}: control period {:g} s (until a mission says otherwise), {}; status {:g} Hz{}", to_string(o.loop),
            service->period_s(), pacing, o.status_hz, exit_note);
  log->info("{}; {}", service->sched_detail(), service->mlock_detail());
  service->run(interrupted);
  hexnav::StopSignals::exit_watchdog(10.0, "hexnav-executive", kExitOk);
  if (signal_seen != 0) log->info("{}, stopped", hexnav::StopSignals::name(signal_seen));
  log->info("{}", service->stats_text());
  if (!o.stats_json.empty()) log->info("stats written to {}", o.stats_json);
  return kExitOk;
}
