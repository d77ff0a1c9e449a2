#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "hexnav/hil/simulator.hpp"

namespace hexnav::hil {

namespace {

using Json = nlohmann::ordered_json;

Json to_json(const Percentiles& p) { return {{"count", p.count}, {"p50", p.p50}, {"p99", p.p99}, {"max", p.max}}; }

}  // namespace

std::string dds_json(const DdsStats& d) {
  Json j;
  j["mode"] = to_string(d.mode);
  j["speed"] = d.speed;
  j["mission_id"] = d.mission_id;
  j["vehicle_id"] = d.vehicle_id;
  j["domain"] = d.domain;
  j["ticks"] = d.ticks;
  j["commands"] = d.commands;
  j["ignored_commands"] = d.ignored_commands;
  j["latency_us"] = to_json(d.latency_us);
  j["step_timeouts"] = d.step_timeouts;
  j["resends"] = d.resends;
  j["copied_ticks"] = d.copied;
  j["duplicate_commands"] = d.duplicate_commands;
  j["plan_waits"] = {{"count", d.plan_waits}, {"total_ms", d.plan_wait_ms}};
  j["withheld_states"] = d.withheld_states;
  j["threat_reports"] = d.threat_reports;
  j["forged_statuses"] = d.forged_statuses;
  j["rexmit_bytes"] = {{"vehicle_state", d.rexmit_bytes_state}, {"sim_clock", d.rexmit_bytes_clock}};
  j["loop"] = {{"jitter_us", to_json(d.jitter_us)}, {"work_us", to_json(d.work_us)}, {"overruns", d.overruns}};
  j["failsafe"] = {{"events", d.failsafe_events},
                   {"ticks", d.failsafe_ticks},
                   {"engage_ms", d.failsafe_engage_ms},
                   {"brake_s", d.failsafe_brake_s}};
  if (d.have_status) {
    j["executive"] = {{"sync_timeouts", d.exec_sync_timeouts},   {"stale_ticks", d.exec_stale_ticks},
                      {"rejected_states", d.exec_rejected_states}, {"rejected_threats", d.exec_rejected_threats},
                      {"rejected_paths", d.exec_rejected_paths},  {"realtime_sched", d.exec_realtime_sched}};
  } else {
    j["executive"] = nullptr;
  }
  Json outer;
  outer["dds"] = j;
  return outer.dump();
}

std::string dds_text(const DdsStats& d) {
  std::string s = fmt::format("  dds          {}", to_string(d.mode));
  if (d.mode == ClockMode::realtime) s += fmt::format(" x{:.{}f}", d.speed, d.speed < 10 ? 1 : 0);
  s += fmt::format(", mission {}, domain {}, {} ticks; ", d.mission_id, d.domain, d.ticks);
  if (d.mode == ClockMode::lockstep) {
    s += fmt::format("state -> command p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us; {} step timeouts; {} plan waits ({:.0f} ms)",
                     d.latency_us.p50, d.latency_us.p99, d.latency_us.max, d.step_timeouts, d.plan_waits, d.plan_wait_ms);
    if (d.resends > 0) s += fmt::format("; {} ticks sent again", d.resends);
    if (d.copied > 0) s += fmt::format("; {} with copies (packet loss)", d.copied);
  } else {
    s += fmt::format("loop jitter p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us, {} overruns", d.jitter_us.p50, d.jitter_us.p99,
                     d.jitter_us.max, d.overruns);
  }
  if (d.rexmit_bytes_state > 0 || d.rexmit_bytes_clock > 0)
    s += fmt::format("; retransmitted (lost packets repaired): state {} B, clock {} B", d.rexmit_bytes_state, d.rexmit_bytes_clock);
  if (d.withheld_states > 0) s += fmt::format("; {} states withheld", d.withheld_states);
  if (d.failsafe_events > 0) s += fmt::format("; command-loss fail-safe {} times ({} periods)", d.failsafe_events, d.failsafe_ticks);
  return s + "\n";
}

void add_clock_run(DdsStats& d, const ClockRun& run) {
  d.ticks = run.ticks;
  d.commands = run.commands;
  d.latency_us = run.latency_us;
  d.step_timeouts = run.step_timeouts;
  d.resends = run.resends;
  d.copied = run.copied;
  d.plan_waits = run.plan_waits;
  d.plan_wait_ms = run.plan_wait_ms;
  d.jitter_us = run.jitter_us;
  d.work_us = run.work_us;
  d.overruns = run.overruns;
  d.failsafe_events = run.failsafe_events;
  d.failsafe_ticks = run.failsafe_ticks;
  d.failsafe_engage_ms = run.failsafe_engage_ms;
  d.failsafe_brake_s = run.failsafe_brake_s;
}

}  // namespace hexnav::hil
