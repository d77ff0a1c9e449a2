// ServiceOptions' parameter table: each numeric option's default (the struct's initialiser),
// range, unit and meaning once; hexnav-executive's flags, validate() and the docs table use it.
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>

#include "hexnav/executive/adapter/service.hpp"
#include "hexnav/executive/adapter/threat_changes.hpp"

namespace hexnav::executive::adapter {

namespace {

using O = ServiceOptions;
using params::Range;

// A parameter of the threat limits inside the options (ThreatLimits has no table of its own).
template <typename T>
params::Param<O> threat_limit(std::string name, std::string unit, T ThreatLimits::*member, Range range, std::string description) {
  params::Param<O> p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.kind = std::is_integral_v<T> ? params::Kind::integer : params::Kind::real;
  p.range = std::move(range);
  p.source = "ours";
  p.description = std::move(description);
  const auto get = params::getter(member);
  const auto set = params::setter(member);
  p.get = [get](const O& o) { return get(o.threat_limits); };
  p.set = [set](O& o, double v) { set(o.threat_limits, v); };
  return p;
}

}  // namespace

const params::Table<ServiceOptions>& service_params() {
  static const params::Table<O> table = [] {
    params::Table<O> t("executive_service");
    t.add("domain", "", &O::domain, Range::closed(0, 230), "Cyclone", "DDS domain id").flag("--domain");
    t.add("vehicle_id", "", &O::vehicle_id, Range::closed(0, 4294967295.0), "ours",
          "the vehicle this executive flies (the key of its topics)")
        .flag("--vehicle-id");
    // hexnav-executive took [1e-3, 1000] (its CLI check), validate() (0, 1000]: the CLI's holds.
    t.add("speed", "", &O::speed, Range::closed(dds::profile::kMinSpeed, dds::profile::kMaxSpeed), "ours",
          "real time: simulated seconds per wall second (the period is control_period_s / speed)")
        .flag("--speed");
    t.add("command_deadline_s", "s", &O::command_deadline_s,
          Range::closed(dds::profile::kMinCommandDeadlineSimS, dds::profile::kMaxCommandDeadlineSimS), "ours (3 periods)",
          "simulated seconds between VelocityCommands the writer promises (its DDS deadline is this / speed; "
          "hexnav-sim's must be at least this)")
        .flag("--command-deadline");
    t.add("rt_priority", "", &O::rt_priority, Range::closed(1, 99).or_off(0, "do not ask"), "ours",
          "SCHED_FIFO priority of the loop thread")
        .flag("--rt-priority");
    // hexnav-executive took [0.1, 100] (its CLI check), validate() (0, 100]: the CLI's holds.
    t.add("status_hz", "Hz", &O::status_hz, Range::closed(0.1, 100), "ours", "ExecutiveStatus rate, besides every change")
        .flag("--status-hz");
    t.add("exit_after_s", "s", &O::exit_after_s, Range::above(0).or_off(0, "until SIGINT/SIGTERM"), "ours",
          "stop after this many wall seconds")
        .flag("--exit-after");
    // A uint64: CLI11 parses it, every value up to 2^64 - 1 (a double would round beyond 2^53).
    t.add("command_seq_window", "us", &O::command_seq_window, Range::at_least(1), "ours (7 days)",
          "reject a FlightCommand whose seq leads both the last one taken and this host's clock in microseconds by more "
          "than this (no command can make later ones stale; an ABORT is taken whatever its seq)")
        .flag("--command-seq-window")
        .flag_by_hand();
    t.add(threat_limit("threat_limits.per_source", "", &ThreatLimits::per_source, Range::closed(1, kMaxThreats),
                       "live threats one source_id may have known at once; its new ids beyond are refused and counted"))
        .flag("--threat-per-source");
    // hexnav-executive took [1, 1e6] (its CLI check), validate() (0, 1e6]: the CLI's holds.
    t.add(threat_limit("threat_limits.max_radius_m", "m", &ThreatLimits::max_radius_m, Range::closed(1, 1e6),
                       "a ThreatReport with a larger radius is implausible: rejected and counted"))
        .flag("--threat-max-radius");
    // hexnav-executive took [1, 1e9] (its CLI check), validate() any finite > 0: the CLI's holds.
    t.add(threat_limit("threat_limits.max_center_m", "m", &ThreatLimits::max_center_m, Range::closed(1, 1e9),
                       "a ThreatReport whose centre has |x| or |y| above this is implausible: rejected and counted"))
        .flag("--threat-max-center");
    // Not on the command line: for tests and embedders.
    t.add("sync_timeout_s", "s", &O::sync_timeout_s, Range::left_open(0, 60), "ours",
          "lockstep: the longest wall-clock wait for what SimClock announced");
    t.add("window_ticks", "", &O::window_ticks, Range::closed(1, 100000), "ours", "ticks in ExecutiveStatus' p50/p99 window");
    t.add("path_cells_capacity", "", &O::path_cells_capacity, Range::closed(1, 1 << 24), "ours",
          "GlobalPath cells reserved in the path buffers (a longer path grows them once, in the loop)");
    return t;
  }();
  return table;
}

Result<void> ServiceOptions::validate() const { return service_params().validate(*this); }

}  // namespace hexnav::executive::adapter
