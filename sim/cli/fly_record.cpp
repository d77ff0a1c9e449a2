// `hexnav fly --record`: the offline flight as the DDS topics of the same mission flown by
// `hexnav mission` would carry it (docs/recording.md#hexnav-fly---record).
#include "fly_record.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "hexnav/bridge/cdr.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/wire/modes.hpp"
#include "hexnav/mcap/topic_recording.hpp"
#include "hexnav/mission_planner/adapter/conversions.hpp"
#include "hexnav/mission_planner/replan.hpp"

namespace hexnav::cli {

namespace {

std::int64_t ns(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }
std::uint64_t uns(double t_s) { return t_s > 0 ? static_cast<std::uint64_t>(std::llround(t_s * 1e9)) : 0; }

template <class T>
std::string_view topic() {
  return dds::TopicTraits<T>::name;
}

}  // namespace

Result<std::uint64_t> record_flight(const std::filesystem::path& file, const Scenario& sc,
                                    const flight::FlightResult& r, std::uint64_t seed, bool exact_planner) {
  auto rec = mcap::TopicRecording::open(file);
  if (!rec) return rec.error();
  constexpr std::uint32_t kVehicle = 1;
  constexpr std::uint64_t kMission = 1;
  std::uint64_t count = 0;
  const auto put = [&](std::string_view t, double t_s, const std::string& cdr) {
    if (rec->write(t, uns(t_s), uns(t_s), cdr)) ++count;
  };

  // t = 0: the ground station's mission and the planner's plan 1.
  {
    dds::Sample<hexnav_msg_MissionRequest> m;
    m->vehicle_id = kVehicle;
    m->mission_id = kMission;
    m->seed = seed;
    m->algorithm = exact_planner ? hexnav_msg_ALGO_EXACT : hexnav_msg_ALGO_ICACO;
    if (auto bad = dds::set_scenario_fields(*m, sc)) return *bad;  // one vehicle: never (fleets are not recorded)
    put(topic<hexnav_msg_MissionRequest>(), 0.0, bridge::to_cdr(*m));
  }
  planner::adapter::Mission mission;
  mission.vehicle_id = kVehicle;
  mission.mission_id = kMission;
  mission.seed = seed;
  mission.algorithm = exact_planner ? planner::adapter::Algorithm::exact : planner::adapter::Algorithm::icaco;
  mission.scenario = sc;
  const auto path = [&](std::uint32_t plan_id, double t_s, const std::vector<Cell>& cells, std::vector<Cell> keys,
                        std::optional<Vec2> via, double ms, std::optional<double> gap, bool deadline_hit, bool ok,
                        const std::string& reason) {
    planner::adapter::Answer a;
    a.vehicle_id = kVehicle;
    a.mission_id = kMission;
    a.plan_id = plan_id;
    a.status = ok ? planner::adapter::AnswerStatus::ok : planner::adapter::AnswerStatus::no_path;
    a.reason = reason;
    a.algorithm = mission.algorithm;
    a.seed = seed + plan_id - 1;
    a.cells = cells;
    a.key_nodes = std::move(keys);
    a.via_m = via;
    a.runtime_ms = ms;
    a.gap_pct = gap;
    a.deadline_hit = deadline_hit;
    dds::Sample<hexnav_msg_GlobalPath> g;
    planner::adapter::to_global_path(a, &mission, ns(t_s), *g);
    put(topic<hexnav_msg_GlobalPath>(), t_s, bridge::to_cdr(*g));
  };
  path(1, 0.0, r.global_path, r.key_nodes, std::nullopt, r.plan_ms, r.plan_gap_pct, false, true, "");

  const double dt = r.samples.size() > 1 ? r.samples[1].t_s - r.samples[0].t_s : 0.1;
  std::size_t next_popup_event = 0, next_replan = 0;
  std::uint64_t generation = 0;
  std::uint32_t plan_id = 1;
  // Pop-ups in the order they appeared, with their scenario index as threat id.
  std::vector<std::pair<double, int>> appear;
  for (std::size_t i = 0; i < r.popups.size(); ++i)
    if (r.popups[i].appeared_s >= 0) appear.emplace_back(r.popups[i].appeared_s, static_cast<int>(i));
  std::sort(appear.begin(), appear.end());
  const auto clock = [&](std::size_t tick, double t, hexnav_msg_SimState state) {
    hexnav_msg_SimClock c{};
    c.vehicle_id = kVehicle;
    c.stamp_ns = ns(t);
    c.tick = tick;
    c.period_ns = ns(dt);
    c.mode = hexnav_msg_CLOCK_MODE_LOCKSTEP;
    c.state = state;
    c.mission_id = kMission;
    c.state_seq = std::min<std::size_t>(tick + 1, r.samples.size());
    c.threat_generation = generation;
    c.plan_id = plan_id;
    put(topic<hexnav_msg_SimClock>(), t, bridge::to_cdr(c));
  };
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const flight::Sample& s = r.samples[k];
    const double t = s.t_s;
    for (; next_popup_event < appear.size() && appear[next_popup_event].first <= t + 1e-9; ++next_popup_event) {
      const auto& [at, idx] = appear[next_popup_event];
      const auto& ev = r.popups[static_cast<std::size_t>(idx)];
      const Popup* p = nullptr;
      for (const Popup& q : sc.popups)
        if (q.name == ev.name) p = &q;
      if (p == nullptr) continue;
      hexnav_msg_ThreatReport tr{};
      tr.source_id = 1;
      tr.threat_id = idx;
      tr.stamp_ns = ns(at);
      dds::set_bounded(tr.name, p->name);
      tr.center_m = {p->center_m.x, p->center_m.y};
      tr.radius_m = p->radius_m;
      tr.generation = ++generation;
      put(topic<hexnav_msg_ThreatReport>(), at, bridge::to_cdr(tr));
    }
    for (; next_replan < r.replan_events.size() && r.replan_events[next_replan].t_s <= t + 1e-9; ++next_replan) {
      const flight::ReplanEvent& e = r.replan_events[next_replan];
      ++plan_id;
      std::optional<Vec2> via;
      if (e.pocket_exit && e.key_nodes_m.size() > 1) via = e.key_nodes_m[1];
      path(plan_id, e.t_s, e.cells, e.ok ? planner::replan_key_nodes(sc.map.grid(), e.cells) : std::vector<Cell>{}, via,
           e.planner_ms, e.gap_pct, e.deadline_hit, e.ok, e.message);
    }
    hexnav_msg_VehicleState v{};
    v.vehicle_id = kVehicle;
    v.stamp_ns = ns(t);
    v.seq = k + 1;
    v.x_m = s.state.position_m.x;
    v.y_m = s.state.position_m.y;
    v.heading_rad = s.state.heading_rad;
    v.v_mps = s.state.v_mps;
    v.omega_radps = s.state.omega_radps;
    put(topic<hexnav_msg_VehicleState>(), t, bridge::to_cdr(v));
    clock(k, t, hexnav_msg_SIM_RUNNING);
    // The command of tick k is what the vehicle flew until tick k + 1 (the next sample's speed
    // and turn rate, mode and sub-path: the executive's output recorded after the move).
    if (k + 1 < r.samples.size()) {
      const flight::Sample& n = r.samples[k + 1];
      hexnav_msg_VelocityCommand vc{};
      vc.vehicle_id = kVehicle;
      vc.stamp_ns = ns(t);
      vc.seq = k + 1;
      vc.state_seq = k + 1;
      vc.tick = k;
      vc.v_mps = n.state.v_mps;
      vc.omega_radps = n.state.omega_radps;
      vc.mode = executive::adapter::to_msg(n.mode);
      vc.reason = executive::adapter::to_msg(n.reason);
      vc.subpath = n.subpath;
      vc.plan_id = plan_id;
      vc.fallback = n.fallback;
      vc.cycle_us = static_cast<float>(n.cycle_us);
      put(topic<hexnav_msg_VelocityCommand>(), t, bridge::to_cdr(vc));
    }
  }
  // The simulator's last clock: the mission is over (tick N, as hexnav-sim numbers it).
  clock(r.samples.size(), static_cast<double>(r.samples.size()) * dt, hexnav_msg_SIM_FINISHED);
  if (auto c = rec->close(); !c) return c.error();
  return count;
}

}  // namespace hexnav::cli
