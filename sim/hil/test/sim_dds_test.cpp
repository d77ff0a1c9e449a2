// The simulator over DDS against a test participant that plays the mission planner and a
// lockstep executive in-process (the executive core stepping once per SimClock tick, the
// planner answering with flight::exact_planner / replan_around as hexnav fly does), every case
// on its own DDS domain (40..46, 49) on loopback. Every sample the player sees is recorded and the
// cases assert on those histories. Nothing here waits by sleeping: the player holds a command or
// an answer back for a while (a slow executive or planner) while watching the clock, and the
// verdicts are what it saw then, never how long anything took.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>

#include "library.hpp"
#include "hexnav/common/path.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/adapter/modes.hpp"
#include "hexnav/flight/flight.hpp"
#include "hexnav/hil/simulator.hpp"

using namespace hexnav;
using namespace hexnav::dds;
using namespace std::chrono_literals;
using hil::ClockMode;
using hil::SimOptions;
using hil::SimOutcome;

namespace {

using hexnav::test::load;

executive::ExecutiveConfig config_of(const Scenario& s) { return *executive::ExecutiveConfig::from_overrides(s.uav, s.source); }

struct PlayerConfig {
  bool reject = false;           // answer the mission with PLAN_REJECTED
  std::set<long> skip_ticks;     // ticks it steps but does not answer
  long delay_tick = -1;          // the tick whose command it holds back ...
  int delay_ms = 0;              // ... this long, watching for a later tick meanwhile
  int replan_delay_ms = 0;       // the planner's answer to a replan is held back this long, likewise
};

// The mission planner and a lockstep executive in one test participant.
class Player {
 public:
  Player(dds_domainid_t domain, PlayerConfig cfg)
      : cfg_(std::move(cfg)),
        p_(domain),
        mission_topic_(p_, profile::mission_request()),
        path_topic_(p_, profile::global_path()),
        request_topic_(p_, profile::replan_request()),
        threat_topic_(p_, profile::threat_report()),
        state_topic_(p_, profile::vehicle_state()),
        command_topic_(p_, profile::velocity_command()),
        clock_topic_(p_, profile::sim_clock()),
        status_topic_(p_, profile::executive_status()),
        missions_(p_, mission_topic_, profile::mission_request()),
        threats_(p_, threat_topic_, profile::threat_report()),
        states_(p_, state_topic_, profile::vehicle_state()),
        clocks_(p_, clock_topic_, profile::sim_clock()),
        paths_(p_, path_topic_, profile::global_path()),
        requests_(p_, request_topic_, profile::replan_request()),
        commands_(p_, command_topic_, profile::velocity_command()),
        status_(p_, status_topic_, profile::executive_status()),
        ws_(p_) {
    ws_.attach(missions_.data_condition(), 1);
    ws_.attach(threats_.data_condition(), 2);
    ws_.attach(states_.data_condition(), 3);
    ws_.attach(clocks_.data_condition(), 4);
    th_ = std::thread([this] { run(); });
  }
  ~Player() { stop(); }

  // Waits up to `within` for the player to have seen the mission end (SIM_FINISHED and the
  // disposals, or the rejection sent), then stops its thread, so the histories below can be read.
  // True when it had seen the end.
  bool finish(std::chrono::milliseconds within) {
    {
      std::unique_lock<std::mutex> lock(m_);
      finished_ = cv_.wait_for(lock, within, [&] { return done_; });
    }
    stop();
    return finished_;
  }
  bool done() const { return finished_; }

  // Histories (read after finish()).
  std::vector<hexnav_msg_SimClock> clocks;
  std::vector<hexnav_msg_VehicleState> states;
  std::vector<long> answered;
  int threat_reports = 0;
  int threat_disposals = 0;
  bool clock_ran_ahead = false;  // a tick came while the previous one's command was held back
  bool clock_ran_ahead_of_plan = false;  // a tick came while a replan answer was held back
  double held_us = 0.0;          // how long the held-back command was held (steady clock)
  int replans_held = 0;          // replan answers held back
  std::string mission_source;
  bool mission_was_fields = false;
  std::string error;

 private:
  void run();
  bool step_tick(const hexnav_msg_SimClock& c);
  void take_threats_and_states();
  // Holds for ms, taking clocks meanwhile; true when one of a tick after `tick` came.
  bool hold_watching_clock(int ms, std::uint64_t tick);
  void mark_done() {
    std::lock_guard<std::mutex> lock(m_);
    done_ = true;
    cv_.notify_all();
  }
  void stop() {
    quit_ = true;
    if (th_.joinable()) th_.join();
  }

  PlayerConfig cfg_;
  Participant p_;
  Topic<hexnav_msg_MissionRequest> mission_topic_;
  Topic<hexnav_msg_GlobalPath> path_topic_;
  Topic<hexnav_msg_ReplanRequest> request_topic_;
  Topic<hexnav_msg_ThreatReport> threat_topic_;
  Topic<hexnav_msg_VehicleState> state_topic_;
  Topic<hexnav_msg_VelocityCommand> command_topic_;
  Topic<hexnav_msg_SimClock> clock_topic_;
  Topic<hexnav_msg_ExecutiveStatus> status_topic_;
  Reader<hexnav_msg_MissionRequest> missions_;
  Reader<hexnav_msg_ThreatReport> threats_;
  Reader<hexnav_msg_VehicleState> states_;
  Reader<hexnav_msg_SimClock> clocks_;
  Writer<hexnav_msg_GlobalPath> paths_;
  Writer<hexnav_msg_ReplanRequest> requests_;
  Writer<hexnav_msg_VelocityCommand> commands_;
  Writer<hexnav_msg_ExecutiveStatus> status_;
  WaitSet ws_;
  std::thread th_;
  std::atomic<bool> quit_{false};
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;      // guarded by m_
  bool finished_ = false;  // the test thread's: finish() saw done_

  std::optional<Scenario> scenario_;
  std::optional<executive::Executive> exec_;
  executive::ExecutiveConfig config_;
  std::uint64_t mission_id_ = 0;
  std::uint64_t seed_ = 1;
  std::uint32_t plan_id_ = 0;
  std::uint64_t generation_ = 0;
  std::uint64_t command_seq_ = 0;
  std::vector<hexnav_msg_SimClock> pending_;
};

void write_path(Writer<hexnav_msg_GlobalPath>& w, const Grid& g, std::uint64_t mission, std::uint32_t plan_id, const std::vector<Cell>& cells,
                const std::string& reason, hexnav_msg_PlanStatus status) {
  Sample<hexnav_msg_GlobalPath> m;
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
  const std::vector<Cell> keys = cells.empty() ? std::vector<Cell>{} : key_nodes(g, cells);
  reserve(m->key_node_cells, static_cast<uint32_t>(keys.size()));
  reserve(m->key_nodes_m, static_cast<uint32_t>(keys.size()));
  m->key_node_cells._length = m->key_nodes_m._length = static_cast<uint32_t>(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    m->key_node_cells._buffer[i] = {keys[i].row, keys[i].col};
    m->key_nodes_m._buffer[i] = {g.center(keys[i]).x, g.center(keys[i]).y};
  }
  w.write(*m);
}

void Player::take_threats_and_states() {
  threats_.take_each([&](const hexnav_msg_ThreatReport& t, const dds_sample_info_t& info) {
    if (info.instance_state != DDS_IST_ALIVE) ++threat_disposals;
    if (!info.valid_data) return;
    ++threat_reports;
    generation_ = std::max(generation_, t.generation);
    if (exec_) exec_->report_popup(t.threat_id, {t.center_m.x_m, t.center_m.y_m}, t.radius_m);
  });
  states_.take_each([&](const hexnav_msg_VehicleState& s, const dds_sample_info_t& info) {
    if (info.valid_data) states.push_back(s);
  });
  clocks_.take_each([&](const hexnav_msg_SimClock& c, const dds_sample_info_t& info) {
    if (!info.valid_data) return;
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
      mission_was_fields = r.scenario_yaml == nullptr || *r.scenario_yaml == '\0';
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
  const flight::PlanAnswer plan = flight::exact_planner()(scenario_->map, scenario_->cost_model(), scenario_->start, scenario_->goal, seed_);
  write_path(paths_, g, mission_id_, 1, plan.cells, "", hexnav_msg_PLAN_OK);
  plan_id_ = 1;
  config_ = config_of(*scenario_);
  config_.popup_capacity = std::max(config_.popup_capacity, static_cast<int>(scenario_->popups.size()));
  exec_.emplace(scenario_->map, config_);
  exec_->set_path(path_points(g, key_nodes(g, plan.cells)));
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
  if (cfg_.skip_ticks.count(k) == 0) {
    commands_.write(m);
    answered.push_back(k);
  }
  if (k == cfg_.delay_tick) held_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - hold_start).count();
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
      exec_->set_path(path_points(g, key_nodes(g, a.plan.cells)));
      write_path(paths_, g, mission_id_, 1 + req.id, a.plan.cells, "", hexnav_msg_PLAN_OK);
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

SimOptions options(int domain) {
  SimOptions o;
  o.domain = domain;
  o.open_domain = false;
  o.mission_id = 1000 + static_cast<std::uint64_t>(domain);
  o.algo = hil::Algorithm::exact;
  o.quiet = true;
  return o;
}

// Runs the simulator against a player on its own domain; the player's histories stay readable.
struct Run {
  Run(int domain_id, const Scenario& s, SimOptions o, PlayerConfig cfg = {})
      : domain(domain_id, loopback_config_xml()), player(domain_id, std::move(cfg)) {
    const std::string yaml = to_yaml(s);
    const hil::Log log = [](const std::string& line) { UNSCOPED_INFO("sim: " << line); };
    outcome = hil::run_mission(o, s, yaml, config_of(s), log);
    player.finish(10s);
  }
  Domain domain;
  Player player;
  SimOutcome outcome;
};

// hexnav fly with the exact planner: the reference record.
flight::FlightResult fly_reference(const Scenario& s, double max_time_s = 0.0) {
  flight::FlightOptions o;
  o.exec = config_of(s);
  o.max_time_s = max_time_s;
  auto r = flight::fly(s, o, flight::exact_planner());
  REQUIRE(r.ok());
  return std::move(*r);
}

void check_same_flight(const flight::FlightResult& sim, const flight::FlightResult& fly) {
  CHECK(flight::trajectory_csv(sim) == flight::trajectory_csv(fly));
  CHECK(sim.reached == fly.reached);
  CHECK(sim.end_reason == fly.end_reason);
  CHECK(sim.cost.cost == fly.cost.cost);
  CHECK(sim.subpath_times_s == fly.subpath_times_s);
  CHECK(sim.min_clearance_m == fly.min_clearance_m);
  CHECK(sim.violations == fly.violations);
  CHECK(sim.replans == fly.replans);
  REQUIRE(sim.replan_events.size() == fly.replan_events.size());
  for (std::size_t i = 0; i < sim.replan_events.size(); ++i) {
    const auto& a = sim.replan_events[i];
    const auto& b = fly.replan_events[i];
    CHECK(a.t_s == b.t_s);
    CHECK(a.reason == b.reason);
    CHECK(a.from == b.from);
    CHECK(a.ok == b.ok);
    CHECK(a.message == b.message);
    CHECK(a.cells == b.cells);
  }
  REQUIRE(sim.popups.size() == fly.popups.size());
  for (std::size_t i = 0; i < sim.popups.size(); ++i) {
    CHECK(sim.popups[i].appeared_s == fly.popups[i].appeared_s);
    CHECK(sim.popups[i].deferred == fly.popups[i].deferred);
  }
}

// Pop-ups that make terrain-20's flight replan (one on the key node [15, 5]) and avoid.
Scenario terrain20_with_popups() {
  Scenario s = load("terrain-20");
  const Grid& g = s.map.grid();
  s.popups = {{"on-key", g.center({15, 5}), 700.0, 100.0}, {"mid", {12000, 16454.5}, 500.0, 300.0}};
  return s;
}

}  // namespace

TEST_CASE("lockstep: one command per tick, and the flight is hexnav fly's, replan and pop-ups included", "[hil][dds]") {
  const Scenario s = terrain20_with_popups();
  Run run(40, s, options(40));
  INFO(run.outcome.error << run.player.error);
  REQUIRE(run.outcome.result);
  CHECK(run.outcome.exit_code == 0);
  const flight::FlightResult fly = fly_reference(s);
  CHECK(fly.replans == 1);
  check_same_flight(*run.outcome.result, fly);

  REQUIRE(run.player.done());
  const auto& clocks = run.player.clocks;
  REQUIRE(clocks.size() >= 2);
  // Ticks 0, 1, 2, ... each once, then SIM_FINISHED; one command for every tick.
  for (std::size_t i = 0; i + 1 < clocks.size(); ++i) {
    INFO("clock " << i);
    CHECK(clocks[i].tick == i);
    CHECK(clocks[i].state == hexnav_msg_SIM_RUNNING);
    CHECK(clocks[i].mode == hexnav_msg_CLOCK_LOCKSTEP);
    CHECK(clocks[i].mission_id == 1040);
    CHECK(clocks[i].period_ns == 100'000'000);
  }
  CHECK(clocks.back().state == hexnav_msg_SIM_FINISHED);
  const hil::DdsStats& d = run.outcome.dds;
  CHECK(d.ticks == static_cast<long>(clocks.size()) - 1);
  CHECK(d.commands == d.ticks);
  CHECK(static_cast<long>(run.player.answered.size()) == d.ticks);
  CHECK(d.step_timeouts == 0);
  CHECK(d.ignored_commands == 0);
  CHECK(d.latency_us.count == d.ticks);
  CHECK(d.latency_us.p50 > 0.0);
  CHECK(d.plan_waits == 1);
  // Every clock announces the state written before it; the plan it announces went up at the replan.
  REQUIRE(run.player.states.size() == clocks.size() - 1);
  for (std::size_t i = 0; i + 1 < clocks.size(); ++i) {
    CHECK(clocks[i].state_seq == run.player.states[i].seq);
    CHECK(clocks[i].stamp_ns == run.player.states[i].stamp_ns);
  }
  CHECK(clocks.front().plan_id == 1);
  CHECK(clocks[clocks.size() - 2].plan_id == 2);
  CHECK(clocks.front().threat_generation == 0);
  CHECK(clocks[clocks.size() - 2].threat_generation == 2);
  // Both pop-ups reported once, and disposed at the end.
  CHECK(run.player.threat_reports == 2);
  CHECK(run.player.threat_disposals == 2);
  CHECK(run.player.mission_source == s.source);
  CHECK_FALSE(run.player.mission_was_fields);
}

TEST_CASE("lockstep: the clock waits for a held-back command and for the planner's answer", "[hil][dds]") {
  Scenario s = load("terrain-20");
  // On key node 1 of the exact plan ([1, 0]) at t = 1 s, 1 km from the vehicle: a replan at once.
  s.popups = {{"on-key-1", s.map.grid().center({1, 0}), 300.0, 1.0}};
  SimOptions o = options(41);
  o.max_time_s = 20.0;
  PlayerConfig cfg;
  cfg.delay_tick = 15;
  cfg.delay_ms = 300;
  cfg.replan_delay_ms = 300;
  Run run(41, s, o, cfg);
  INFO(run.outcome.error << run.player.error);
  REQUIRE(run.outcome.result);
  REQUIRE(run.player.done());
  // No tick came while the command or the answer was held back.
  CHECK_FALSE(run.player.clock_ran_ahead);
  CHECK_FALSE(run.player.clock_ran_ahead_of_plan);
  CHECK(run.player.replans_held == 1);
  const hil::DdsStats& d = run.outcome.dds;
  // The simulator's clock was written before the hold began and the command taken after it ended.
  CHECK(run.player.held_us > 0.0);
  CHECK(d.latency_us.max >= run.player.held_us);
  CHECK(d.step_timeouts == 0);
  CHECK(d.plan_waits == 1);
  CHECK(d.plan_wait_ms > 0.0);
  // Waiting costs no simulated time: still hexnav fly's flight.
  const flight::FlightResult fly = fly_reference(s, 20.0);
  REQUIRE(fly.replan_events.size() == 1);
  CHECK(fly.replan_events[0].t_s == Approx(1.0));
  check_same_flight(*run.outcome.result, fly);
  CHECK(run.outcome.result->end_reason == "time limit");
  CHECK(run.outcome.exit_code == 1);  // not reached
}

TEST_CASE("lockstep: withheld state means no VehicleState and state_seq 0 in the window, and the executive holds", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  SimOptions o = options(42);
  o.max_time_s = 12.0;
  o.withhold_from_s = 5.0;
  o.withhold_to_s = 7.0;
  Run run(42, s, o);
  INFO(run.outcome.error << run.player.error);
  REQUIRE(run.outcome.result);
  REQUIRE(run.player.done());
  int withheld = 0;
  for (const auto& c : run.player.clocks) {
    if (c.state != hexnav_msg_SIM_RUNNING) continue;
    const double t = static_cast<double>(c.stamp_ns) * 1e-9;
    if (t >= 5.0 - 1e-9 && t < 7.0 - 1e-9) {
      CHECK(c.state_seq == 0);
      ++withheld;
    } else {
      CHECK(c.state_seq != 0);
    }
  }
  CHECK(withheld == 20);
  CHECK(run.outcome.dds.withheld_states == 20);
  for (const auto& st : run.player.states) {
    const double t = static_cast<double>(st.stamp_ns) * 1e-9;
    CHECK_FALSE((t >= 5.0 - 1e-9 && t < 7.0 - 1e-9));
  }
  CHECK(run.player.states.size() == run.player.clocks.size() - 1 - 20);
  // The state goes stale 0.35 s after the last one (4.9 s): holding from the command of 5.3 s
  // (recorded at 5.4 s) until the state is back (7.0 s, recorded at 7.1 s).
  int holding = 0, not_holding = 0;
  for (const auto& smp : run.outcome.result->samples) {
    if (smp.t_s > 5.35 && smp.t_s < 7.05) (smp.mode == executive::Mode::holding ? holding : not_holding) += 1;
    if (smp.t_s > 7.25 && smp.t_s < 12.0) CHECK(smp.mode != executive::Mode::holding);
  }
  CHECK(holding == 17);
  CHECK(not_holding == 0);
  CHECK(run.outcome.result->violations == 0);
}

TEST_CASE("lockstep: a missed command is counted and the previous one flown, three in a row end the mission", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  SECTION("one missed tick") {
    SimOptions o = options(43);
    o.max_time_s = 3.0;
    o.step_timeout_s = 0.2;
    PlayerConfig cfg;
    cfg.skip_ticks = {10};
    Run run(43, s, o, cfg);
    INFO(run.outcome.error << run.player.error);
    REQUIRE(run.outcome.result);
    CHECK(run.outcome.dds.step_timeouts == 1);
    CHECK(run.outcome.dds.commands == 29);
    CHECK(run.outcome.result->end_reason == "time limit");
    CHECK(run.outcome.result->samples.size() == 31);
    // Tick 10 flew tick 9's command: same rates.
    const auto& smp = run.outcome.result->samples;
    CHECK(smp[11].state.v_mps == Approx(smp[10].state.v_mps).margin(1.01));
  }
  SECTION("three in a row") {
    SimOptions o = options(44);
    o.max_time_s = 10.0;
    o.step_timeout_s = 0.2;
    PlayerConfig cfg;
    cfg.skip_ticks = {10, 11, 12};
    Run run(44, s, o, cfg);
    REQUIRE(run.outcome.result);
    CHECK(run.outcome.exit_code == 1);
    CHECK(run.outcome.error == "executive not responding");
    CHECK(run.outcome.result->end_reason == "executive not responding");
    CHECK(run.outcome.dds.step_timeouts == 3);
    CHECK(run.outcome.result->samples.size() == 13);  // take-off + ticks 0..11 flown
    REQUIRE(run.player.done());
    CHECK(run.player.clocks.back().state == hexnav_msg_SIM_FINISHED);
  }
}

TEST_CASE("a mission the planner rejects ends with exit status 2 and the planner's reason", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  PlayerConfig cfg;
  cfg.reject = true;
  SimOptions o = options(45);
  o.start_timeout_s = 20.0;
  Run run(45, s, o, cfg);
  CHECK(run.outcome.exit_code == 2);
  CHECK_FALSE(run.outcome.result);
  CHECK_THAT(run.outcome.error, Catch::Contains("mission 1045 rejected by the mission planner: the test planner says no"));
  CHECK(run.player.clocks.empty());  // the clock never started
}

TEST_CASE("the field form carries the mission, and real time flies on the simulator deadlines", "[hil][dds]") {
  const Scenario s = load("u-trap-20");
  SECTION("field form, lockstep") {
    SimOptions o = options(46);
    o.field_form = true;
    o.max_time_s = 20.0;
    Run run(46, s, o);
    INFO(run.outcome.error << run.player.error);
    REQUIRE(run.outcome.result);
    CHECK(run.player.mission_was_fields);
    check_same_flight(*run.outcome.result, fly_reference(s, 20.0));
  }
  SECTION("real time at 50x") {
    SimOptions o = options(49);
    o.mode = ClockMode::realtime;
    o.speed = 50.0;
    o.max_time_s = 10.0;
    const auto w0 = std::chrono::steady_clock::now();
    Run run(49, s, o);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    INFO(run.outcome.error << run.player.error);
    REQUIRE(run.outcome.result);
    const hil::DdsStats& d = run.outcome.dds;
    CHECK(d.mode == ClockMode::realtime);
    CHECK(d.ticks == 100);  // ticks 0..99, each period flown at the next release
    CHECK(run.outcome.result->samples.size() == 101);
    CHECK(run.outcome.result->total_time_s == Approx(10.0));
    CHECK(d.jitter_us.count == 100);
    CHECK(d.commands >= 50);
    CHECK(d.latency_us.count == 0);
    CHECK(wall_s >= 0.19);  // 100 periods of 2 ms at least
    REQUIRE(run.player.done());
    CHECK(run.player.clocks.front().mode == hexnav_msg_CLOCK_REALTIME);
    CHECK(run.player.clocks.front().speed == 50.0);
    // The vehicle flew the executive's commands: it left the start.
    CHECK(run.outcome.result->samples.back().state.position_m.x + run.outcome.result->samples.back().state.position_m.y > 100.0);
  }
}
