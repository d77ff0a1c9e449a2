#include <cstdio>
#include <nlohmann/json.hpp>

#include "hexnav/hil/simulator.hpp"

namespace hexnav::hil {

namespace {

using Json = nlohmann::ordered_json;

Json to_json(const Percentiles& p) { return {{"count", p.count}, {"p50", p.p50}, {"p99", p.p99}, {"max", p.max}}; }

std::string fmt(double v, int decimals = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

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
  j["plan_waits"] = {{"count", d.plan_waits}, {"total_ms", d.plan_wait_ms}};
  j["withheld_states"] = d.withheld_states;
  j["threat_reports"] = d.threat_reports;
  j["loop"] = {{"jitter_us", to_json(d.jitter_us)}, {"work_us", to_json(d.work_us)}, {"overruns", d.overruns}};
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
  std::string s = "  dds          " + std::string(to_string(d.mode));
  if (d.mode == ClockMode::realtime) s += " x" + fmt(d.speed, d.speed < 10 ? 1 : 0);
  s += ", mission " + std::to_string(d.mission_id) + ", domain " + std::to_string(d.domain) + ", " + std::to_string(d.ticks) + " ticks; ";
  if (d.mode == ClockMode::lockstep) {
    s += "state -> command p50 " + fmt(d.latency_us.p50) + " us, p99 " + fmt(d.latency_us.p99) + " us, max " + fmt(d.latency_us.max) +
         " us; " + std::to_string(d.step_timeouts) + " step timeouts; " + std::to_string(d.plan_waits) + " plan waits (" +
         fmt(d.plan_wait_ms, 0) + " ms)";
  } else {
    s += "loop jitter p50 " + fmt(d.jitter_us.p50) + " us, p99 " + fmt(d.jitter_us.p99) + " us, max " + fmt(d.jitter_us.max) + " us, " +
         std::to_string(d.overruns) + " overruns";
  }
  if (d.withheld_states > 0) s += "; " + std::to_string(d.withheld_states) + " states withheld";
  return s + "\n";
}

}  // namespace hexnav::hil
