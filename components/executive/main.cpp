// hexnav-executive: the onboard executive service (docs/executive.md#the-dds-service-hexnav-executive).
// Exit status: 0 after SIGINT/SIGTERM or --exit-after, 1 when DDS fails, 2 on a bad command line.

#include <exception>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "hexnav/common/cli11.hpp"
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
  int domain = 0;
  std::string security;
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 230));
  app.add_option("--vehicle-id", o.vehicle_id, "the vehicle this executive flies (the key of its topics)")->capture_default_str();
  auto* ls = app.add_flag("--lockstep", lockstep, "step once per SimClock tick (the simulator is the clock)");
  auto* rt = app.add_flag("--realtime", realtime, "run on CLOCK_MONOTONIC deadlines (the default)");
  ls->excludes(rt);
  app.add_option("--speed", o.speed, "real time: simulated seconds per wall second")->capture_default_str()->check(CLI::Range(1e-3, 1000.0));
  app.add_option("--command-deadline", o.command_deadline_s,
                 "simulated seconds between VelocityCommands the writer promises (its DDS deadline is this / speed; hexnav-sim's must be at least this)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  app.add_flag("--deadline-qos,!--no-deadline-qos", o.deadline_qos,
               "real time: offer --command-deadline as the VelocityCommand writer's DDS deadline QoS (the default; a vehicle "
               "requesting one matches only such a writer)");
  app.add_flag("--ros2-names", o.ros2_names,
               "also publish ExecutiveStatus for ROS 2: topic rt/hexnav/executive_status, keyless type hexnav_msgs::msg::dds_::ExecutiveStatus_ (ros2/hexnav_msgs; docs/dds.md#ros-2-names)");
  app.add_option("--rt-priority", o.rt_priority, "SCHED_FIFO priority of the loop thread (0: do not ask)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  bool plain = false;
  app.add_option("--security", security,
                 "DDS Security: this role's credentials directory (deploy/security/make-credentials.sh; default $HEXNAV_SECURITY_DIR; "
                 "neither: refused unless --plain)");
  app.add_flag("--plain", plain, "run without DDS Security (as HEXNAV_PLAIN=1 does); without it and without credentials the service refuses to start");
  app.add_flag("--no-mlock", no_mlock, "do not lock memory (mlockall)");
  app.add_option("--status-hz", o.status_hz, "ExecutiveStatus rate, besides every change")->capture_default_str()->check(CLI::Range(0.1, 100.0));
  app.add_option("--exit-after", o.exit_after_s, "stop after this many wall seconds (0: until SIGINT/SIGTERM)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--command-seq-window", o.command_seq_window,
                 "reject a FlightCommand whose seq leads both the last one taken and this host's clock in microseconds by more than this "
                 "(no command can make later ones stale; an ABORT is taken whatever its seq)")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::numeric_limits<std::uint64_t>::max()));
  app.add_option("--threat-per-source", o.threat_limits.per_source,
                 "live threats one source_id may have known at once; its new ids beyond are refused and counted")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--threat-max-radius", o.threat_limits.max_radius_m, "a ThreatReport with a larger radius (m) is implausible: rejected and counted")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e6));
  app.add_option("--threat-max-center", o.threat_limits.max_center_m,
                 "a ThreatReport whose centre has |x| or |y| above this (m) is implausible: rejected and counted")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e9));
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
  o.domain = static_cast<dds_domainid_t>(domain);
  o.loop = lockstep ? LoopKind::lockstep : LoopKind::realtime;
  o.lock_memory = !no_mlock;
  if (auto bad = o.validate()) {
    log->error("{}", *bad);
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
  std::string security_banner;
  if (auto bad = hexnav::dds::setup_security(security, plain, &security_banner, {"executive-" + std::to_string(o.vehicle_id)})) {
    log->error("{}", *bad);
    return kExitUsage;
  }
  log->info("{}", security_banner);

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
  log->info("domain {}, vehicle {}, DDS config {}", domain, o.vehicle_id, hexnav::dds::config_description());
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
