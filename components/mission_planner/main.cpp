// hexnav-mission-planner: the mission planner service (docs/mission-planner.md#the-dds-service-hexnav-mission-planner).
// Exit status: 0 after SIGINT/SIGTERM or --exit-after, 1 when DDS cannot be set up, 2 for a bad
// command line. Logs through hexnav_log (spdlog): --log-level, --log-sink.

#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <exception>
#include <optional>
#include <string>

#include "hexnav/common/heap.hpp"
#include "hexnav/common/cli11.hpp"
#include "hexnav/common/param_cli.hpp"
#include "hexnav/log/log.hpp"
#include "hexnav/common/stop_signals.hpp"

#include "hexnav/dds/config.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/mission_planner/adapter/planner_service.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitDds = 1;
constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  // Plans reuse the pages of the plans before them (docs/mission-planner.md#icaco-at-scale).
  hexnav::retain_freed_memory();
  namespace adapter = hexnav::planner::adapter;
  CLI::App app{"hexnav-mission-planner: plans global paths for missions and replan requests over DDS (docs/mission-planner.md)."};
  adapter::PlannerServiceOptions options;
  std::string security;
  // --domain, --planner-id, --status-period, ..., --exit-after: their ranges and help from the
  // service's table.
  hexnav::params::add_cli_options(app, adapter::planner_service_params(), options);
  bool plain = false;
  app.add_option("--security", security,
                 "DDS Security: this role's credentials directory (deploy/security/make-credentials.sh; default $HEXNAV_SECURITY_DIR; "
                 "neither: refused unless --plain)");
  app.add_flag("--plain", plain, "run without DDS Security (as HEXNAV_PLAIN=1 does); without it and without credentials the service refuses to start");
  app.add_flag("--ros2-names", options.ros2_names,
               "Also publish PlannerStatus for ROS 2: topic rt/hexnav/planner_status, keyless type hexnav_msgs::msg::dds_::PlannerStatus_ (ros2/hexnav_msgs; docs/dds.md#ros-2-names)");
  app.add_flag("--quiet", options.quiet, "Log only errors and failed plans, not every request and answer");
  hexnav::log::Options log_options;
  hexnav::log::add_cli_options(app, log_options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message and usage; help is 0, every bad command line 2.
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  hexnav::log::setup(log_options);
  const auto log = hexnav::log::logger("hexnav-mission-planner");
  if (const hexnav::Result<void> ok = options.validate(); !ok.ok()) {
    log->error("{}", ok.error().to_string());
    return kExitUsage;
  }

  // Told to be secure and unable to: refuse to start, naming the file and the fault.
  const hexnav::Result<std::string> security_banner = hexnav::dds::setup_security(security, plain, {"mission-planner"});
  if (!security_banner) {
    log->error("{}", security_banner.error().to_string());
    return kExitUsage;
  }
  log->info("{}", *security_banner);

  // Before any thread exists (Cyclone starts its own with the domain).
  const hexnav::StopSignals stop_signals;

  std::optional<hexnav::dds::Domain> dds_domain;
  std::optional<adapter::PlannerService> service;
  try {
    dds_domain = hexnav::dds::open_domain(options.domain_id);
    log->info("domain {}, DDS config {}, planner {}, status every {:g} s", options.domain_id, hexnav::dds::config_description(),
              options.planner_id, options.status_period_s);
    service.emplace(options);
  } catch (const std::exception& e) {
    if (hexnav::dds::is_security_refusal(e)) {
      log->error("{}", hexnav::dds::security_refusal(e));
      return kExitUsage;
    }
    log->error("DDS set-up failed: {}", e.what());
    return kExitDds;
  }

  const int sig = stop_signals.wait(options.exit_after_s > 0 ? options.exit_after_s : -1.0);
  log->info("{}, stopping", sig != 0 ? hexnav::StopSignals::name(sig) : "--exit-after reached");
  hexnav::StopSignals::exit_watchdog(10.0, "hexnav-mission-planner", kExitOk);
  service->stop();
  const adapter::PlannerCounters c = service->counters();
  log->info("stopped after {} missions, {} replans, {} rejected, {} with no path", c.missions, c.replans, c.rejected, c.no_path);
  service.reset();
  return kExitOk;
}
