#include "mission_player.hpp"

#include <algorithm>

#include "hexnav/common/path.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/wire/modes.hpp"
#include "hexnav/flight/flight.hpp"

namespace hexnav::hil::test {

using namespace hexnav::dds;
using namespace std::chrono_literals;

namespace {

executive::ExecutiveConfig config_of(const Scenario& s) { return *executive::ExecutiveConfig::from_overrides(s.uav, s.source); }

void write_path(Writer<hexnav_msg_GlobalPath>& w, const Grid& g, std::uint64_t mission, std::uint32_t plan_id, const std::vector<Cell>& cells,
                const std::string& reason, hexnav_msg_PlanStatus status, std::vector<Cell> keys = {},
                const flight::Plan* answer = nullptr) {
  Sample<hexnav_msg_GlobalPath> m;
  // The certificate, as the planner service fills it (-1: none).
  m->gap_pct = answer != nullptr && answer->gap_pct() ? *answer->gap_pct() : -1.0;
  m->optimum_cost = answer != nullptr && answer->optimum_cost ? *answer->optimum_cost : -1.0;
  m->deadline_hit = answer != nullptr && answer->deadline_hit();
  // What flies, as the planner service fills it (docs/mission-planner.md#what-flies).
  const bool ok = status == hexnav_msg_PLAN_OK && !cells.empty() && answer != nullptr;
  set_bounded(m->flown, ok ? answer->flown : std::string());
  set_bounded(m->flown_why, ok ? answer->flown_why : std::string());
  m->optimum_turns = ok && answer->optimum_turns ? *answer->optimum_turns : -1;
  m->vehicle_id = 1;
  m->mission_id = mission;
  m->plan_id = plan_id;
  m->status = status;
  set_bounded(m->reason, reason);
  set_bounded(m->algorithm, "exact");
  m->runtime_ms = 2.5;
  reserve(m->cells, static_cast<uint32_t>(cells.size()));
  m->cells._length = static_cast<uint32_t>(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) m->cells._buffer[i] = {cells[i].row, cells[i].col};
  // A replan's key nodes come with it (planner::replan_key_nodes); a mission's are key_nodes(cells).
  if (keys.empty() && !cells.empty()) keys = key_nodes(g, cells);
  reserve(m->key_node_cells, static_cast<uint32_t>(keys.size()));
  reserve(m->key_nodes_m, static_cast<uint32_t>(keys.size()));
  m->key_node_cells._length = m->key_nodes_m._length = static_cast<uint32_t>(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    m->key_node_cells._buffer[i] = {keys[i].row, keys[i].col};
    m->key_nodes_m._buffer[i] = {g.center(keys[i]).x, g.center(keys[i]).y};
  }
  w.write(*m);
}

}  // namespace

void Player::take_threats_and_states() {
  threats_.take_each([&](const hexnav_msg_ThreatReport& t, const dds_sample_info_t& info) {
    if (info.instance_state != DDS_IST_ALIVE) ++threat_disposals;
    if (!info.valid_data) return;
    ++threat_reports;
    generation_ = std::max(generation_, t.generation);
    if (exec_) exec_->report_popup(t.threat_id, {t.center_m.x_m, t.center_m.y_m}, t.radius_m);
  });
  // The simulator's hand-over sends an overdue tick again (state and clock, the same samples):
  // a repeat is no news; a repeat of the tick answered last is answered again, as the executive
  // service does (docs/dds.md#lockstep).
  states_.take_each([&](const hexnav_msg_VehicleState& s, const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    if (!states.empty() && s.seq == states.back().seq) {
      ++repeated_states;
      return;
    }
    states.push_back(s);
  });
  clocks_.take_each([&](const hexnav_msg_SimClock& c, const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    if (!clocks.empty() && c.tick == clocks.back().tick && c.state == clocks.back().state) {
      ++repeated_clocks;
      if (last_command_ && last_command_->tick == c.tick) commands_.write(*last_command_);
      return;
    }
    clocks.push_back(c);
    pending_.push_back(c);
  });
}

void Player::run() {
  // The mission.
  while (!quit_ && !scenario_) {
    ws_.wait(DDS_MSECS(20));
    missions_.take_each([&](const hexnav_msg_MissionRequest& r, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      mission_id_ = r.mission_id;
      seed_ = r.seed;
      mission_source = r.source ? r.source : "";
      mission_name = r.name ? r.name : "";
      auto s = scenario_from_request(r);
      if (!s) {
        error = s.error().to_string();
        return;
      }
      scenario_ = std::move(*s);
    });
    take_threats_and_states();
  }
  if (!scenario_) return;
  const Grid& g = scenario_->map.grid();
  if (cfg_.reject) {
    write_path(paths_, g, mission_id_, 1, {}, "the test planner says no", hexnav_msg_PLAN_REJECTED);
    mark_done();
    return;
  }
  const flight::Plan plan = flight::exact_planner()(scenario_->map, scenario_->cost_model(), scenario_->start, scenario_->goal, seed_);
  write_path(paths_, g, mission_id_, 1, plan.cells, "", hexnav_msg_PLAN_OK, {}, &plan);
  plan_id_ = 1;
  config_ = config_of(*scenario_);
  config_.popup_capacity = std::max(config_.popup_capacity, static_cast<int>(scenario_->popups.size()));
  exec_.emplace(scenario_->map, config_);
  (void)exec_->set_path(path_points(g, key_nodes(g, plan.cells)));  // refused: counted, as the executive service does
  hexnav_msg_ExecutiveStatus st{};
  st.vehicle_id = 1;
  st.mission_id = mission_id_;
  st.plan_id = 1;
  st.loop = hexnav_msg_LOOP_LOCKSTEP;
  status_.write(st);

  // The ticks.
  for (;;) {
    if (quit_) return;
    take_threats_and_states();
    while (!pending_.empty()) {
      const hexnav_msg_SimClock c = pending_.front();
      if (c.state == hexnav_msg_SIM_FINISHED) {
        // The threats' disposals come on another writer: wait for them (they come before the
        // simulator's writers go: it waits for their acknowledgement).
        const auto end = std::chrono::steady_clock::now() + 10s;
        while (std::chrono::steady_clock::now() < end && threat_disposals < threat_reports) {
          ws_.wait(DDS_MSECS(20));
          take_threats_and_states();
        }
        mark_done();
        return;
      }
      if (!step_tick(c)) break;  // waiting for what the clock announced
      pending_.erase(pending_.begin());
    }
    ws_.wait(DDS_MSECS(20));
  }
}

bool Player::step_tick(const hexnav_msg_SimClock& c) {
  const hexnav_msg_VehicleState* state = nullptr;
  for (auto it = states.rbegin(); c.state_seq != 0 && it != states.rend(); ++it) {
    if (it->seq == c.state_seq) {
      state = &*it;
      break;
    }
  }
  if ((c.state_seq != 0 && state == nullptr) || generation_ < c.threat_generation || plan_id_ < c.plan_id) return false;
  // The newest state at or before this tick (none announced: the executive's own staleness rule).
  const hexnav_msg_VehicleState* latest = state;
  if (latest == nullptr && !states.empty()) latest = &states.back();
  const long k = static_cast<long>(c.tick);
  const double dt = config_.idwa.control_period_s;
  executive::ExecutiveInputs in;
  in.now_s = static_cast<double>(k) * dt;  // as hexnav fly: t = k * dt
  in.has_state = latest != nullptr;
  if (latest != nullptr) {
    in.state.position_m = {latest->x_m, latest->y_m};
    in.state.heading_rad = latest->heading_rad;
    in.state.v_mps = latest->v_mps;
    in.state.omega_radps = latest->omega_radps;
    in.state_stamp_s = state != nullptr ? in.now_s : static_cast<double>(latest->stamp_ns) * 1e-9;
  }
  const executive::ExecutiveOutput& out = exec_->step(in);
  const auto hold_start = std::chrono::steady_clock::now();
  if (k == cfg_.delay_tick && hold_watching_clock(cfg_.delay_ms, c.tick)) clock_ran_ahead = true;
  hexnav_msg_VelocityCommand m{};
  m.vehicle_id = 1;
  m.stamp_ns = c.stamp_ns;
  m.seq = ++command_seq_;
  m.state_seq = state != nullptr ? state->seq : 0;
  m.tick = c.tick;
  m.v_mps = out.command.v_mps;
  m.omega_radps = out.command.omega_radps;
  m.mode = executive::adapter::to_msg(out.mode);
  m.reason = executive::adapter::to_msg(out.reason);
  m.subpath = out.subpath;
  m.plan_id = plan_id_;
  m.replan_request_id = exec_->replan_request().id;
  m.fallback = out.idwa.fallback;
  m.cycle_us = 7.0f;
  const bool replan = out.replan_requested;
  const executive::ReplanRequest req = exec_->replan_request();
  // The hold ends where the write begins: the simulator may take the command before dds_write
  // returns to this thread (under load by a few hundred microseconds), so the hold is measured
  // before the write, never including it.
  if (k == cfg_.delay_tick) held_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - hold_start).count();
  if (cfg_.skip_ticks.count(k) == 0) {
    commands_.write(m);
    last_command_ = m;
    answered.push_back(k);
  }
  if (replan) {
    Sample<hexnav_msg_ReplanRequest> r;
    r->vehicle_id = 1;
    r->stamp_ns = c.stamp_ns;
    r->mission_id = mission_id_;
    r->request_id = req.id;
    r->reason = *executive::adapter::to_replan_msg(req.reason);
    r->from_m = {req.from_m.x, req.from_m.y};
    r->inflation_m = config_.idwa.safety_radius_m;
    requests_.write(*r);
    const Scenario& s = *scenario_;
    const Grid& g = s.map.grid();
    const flight::ReplanAnswer a = flight::replan_around(s.map, s.cost_model(), req.from_m, s.goal, exec_->known_popups(),
                                                         config_.idwa.safety_radius_m, flight::exact_planner(), seed_ + req.id);
    if (cfg_.replan_delay_ms > 0) {
      ++replans_held;
      if (hold_watching_clock(cfg_.replan_delay_ms, c.tick)) clock_ran_ahead_of_plan = true;
    }
    if (a.plan.cells.empty()) {
      exec_->path_unavailable();
      write_path(paths_, g, mission_id_, 1 + req.id, {}, a.plan.message, hexnav_msg_PLAN_NO_PATH);
    } else {
      (void)exec_->set_path(hexnav::planner::replan_points(g, a));  // refused: counted
      write_path(paths_, g, mission_id_, 1 + req.id, a.plan.cells, "", hexnav_msg_PLAN_OK, a.key_nodes, &a.plan);
    }
    plan_id_ = 1 + req.id;
  }
  return true;
}

bool Player::hold_watching_clock(int ms, std::uint64_t tick) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  for (auto now = std::chrono::steady_clock::now(); now < end; now = std::chrono::steady_clock::now()) {
    ws_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(end - now).count());
    take_threats_and_states();
  }
  return std::any_of(pending_.begin(), pending_.end(), [&](const hexnav_msg_SimClock& n) { return n.tick > tick; });
}

}  // namespace hexnav::hil::test
