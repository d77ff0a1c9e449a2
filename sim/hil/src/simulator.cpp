#include "hexnav/hil/simulator.hpp"

#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include "hexnav/common/path.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/wire/modes.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/rt/periodic.hpp"
#include "hexnav/rt/realtime.hpp"

namespace hexnav::hil {

namespace {

using namespace hexnav::dds;
using executive::Mode;
using executive::Reason;
using Clock = std::chrono::steady_clock;

constexpr auto kSlice = std::chrono::milliseconds(50);  // longest wait between checks of `stop`

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
double us_since(Clock::time_point t0) { return std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); }
Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

hexnav_msg_PlanAlgorithm to_msg(Algorithm a) {
  switch (a) {
    case Algorithm::icaco: return hexnav_msg_ALGO_ICACO;
    case Algorithm::caco: return hexnav_msg_ALGO_CACO;
    case Algorithm::exact: return hexnav_msg_ALGO_EXACT;
  }
  return hexnav_msg_ALGO_ICACO;
}

// A GlobalPath of this mission, as far as the record needs it.
struct PathAnswer {
  hexnav_msg_PlanStatus status = hexnav_msg_PLAN_NO_PATH;
  std::string reason;
  std::vector<Cell> cells;
  double runtime_ms = 0.0;
};

// A ReplanRequest of this mission.
struct RequestInfo {
  Reason reason = Reason::none;
  Vec2 from_m;
};

// The command being flown: what a VelocityCommand carries that the vehicle and the record need.
struct Command {
  std::uint64_t seq = 0;
  std::uint64_t state_seq = 0;
  std::uint64_t tick = 0;
  VelocityCommand rates;
  Mode mode = Mode::idle;
  Reason reason = Reason::none;
  int subpath = 0;
  std::uint32_t plan_id = 0;
  std::uint32_t replan_request_id = 0;
  bool fallback = false;
  double cycle_us = 0.0;
};

class Mission {
 public:
  Mission(const SimOptions& o, const Scenario& s, const std::string& yaml, const executive::ExecutiveConfig& c, const Log& log,
          const std::atomic<bool>* stop)
      : o_(o),
        scenario_(s),
        yaml_(yaml),
        config_(c),
        log_(log),
        stop_(stop),
        domain_(o.open_domain ? open_domain(o.domain) : std::nullopt),
        p_(o.domain),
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
        ws_(p_),
        rec_(s, c, flight::FlightOptions{}.popup_guard_m, flight::FlightOptions{}.hold_settle_s) {
    ws_.attach(paths_.data_condition(), 1);
    ws_.attach(requests_.data_condition(), 2);
    ws_.attach(commands_.data_condition(), 3);
    ws_.attach(status_.data_condition(), 4);
    stats_.mode = o.mode;
    stats_.speed = o.mode == ClockMode::realtime ? o.speed : 0.0;
    stats_.mission_id = o.mission_id;
    stats_.vehicle_id = o.vehicle_id;
    stats_.domain = o.domain;
  }

  SimOutcome run();

 private:
  bool stopped() const { return stop_ != nullptr && stop_->load(); }
  void log(const std::string& line) const {
    if (log_) log_(line);
  }
  // Takes everything waiting on the four readers.
  void pump();
  // Pumps until done() or the deadline (or stop); true when done() held.
  template <class Pred>
  bool wait_for(Clock::time_point deadline, Pred done) {
    for (;;) {
      pump();
      if (done()) return true;
      if (stopped()) return false;
      const auto now = Clock::now();
      if (now >= deadline) return false;
      const auto slice = std::min<Clock::duration>(deadline - now, kSlice);
      ws_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(slice).count());
    }
  }
  bool executive_ready() const {
    return status_seen_ && status_mission_ == o_.mission_id && status_plan_ >= 1 && commands_.matched() >= 1 &&
           clocks_.matched() >= 1 && states_.matched() >= 1;
  }

  void send_mission();
  SimOutcome startup();
  // Pop-ups due, the state (unless withheld), the clock of tick k. Returns the state's seq (0: withheld).
  std::uint64_t publish_tick(long k, double t, const VehicleState& s);
  void write_clock(long k, double t, hexnav_msg_SimState state, std::uint64_t state_seq);
  void fly_lockstep(VehicleModel& vehicle, long steps);
  void fly_realtime(VehicleModel& vehicle, long steps);
  // Records replan request `id` (made at t) with its answer.
  void record_replan(std::uint32_t id, double t);
  void finish_dds();

  const SimOptions& o_;
  const Scenario& scenario_;
  const std::string& yaml_;
  const executive::ExecutiveConfig& config_;
  const Log& log_;
  const std::atomic<bool>* stop_;

  std::optional<Domain> domain_;
  Participant p_;
  Topic<hexnav_msg_MissionRequest> mission_topic_;
  Topic<hexnav_msg_GlobalPath> path_topic_;
  Topic<hexnav_msg_ReplanRequest> request_topic_;
  Topic<hexnav_msg_ThreatReport> threat_topic_;
  Topic<hexnav_msg_VehicleState> state_topic_;
  Topic<hexnav_msg_VelocityCommand> command_topic_;
  Topic<hexnav_msg_SimClock> clock_topic_;
  Topic<hexnav_msg_ExecutiveStatus> status_topic_;
  Writer<hexnav_msg_MissionRequest> missions_;
  Writer<hexnav_msg_ThreatReport> threats_;
  Writer<hexnav_msg_VehicleState> states_;
  Writer<hexnav_msg_SimClock> clocks_;
  Reader<hexnav_msg_GlobalPath> paths_;
  Reader<hexnav_msg_ReplanRequest> requests_;
  Reader<hexnav_msg_VelocityCommand> commands_;
  Reader<hexnav_msg_ExecutiveStatus> status_;
  WaitSet ws_;

  flight::FlightRecorder rec_;
  DdsStats stats_;

  // What has come in.
  std::map<std::uint32_t, PathAnswer> answers_;  // by plan_id
  std::map<std::uint32_t, RequestInfo> requests_seen_;  // by request_id
  std::uint32_t plan_seen_ = 0;
  bool status_seen_ = false;
  std::uint64_t status_mission_ = 0;
  std::uint32_t status_plan_ = 0;
  // Lockstep: the tick whose command is awaited and the command when it came.
  long awaiting_tick_ = -1;
  std::optional<Command> tick_command_;
  // Real time: the newest command.
  std::optional<Command> newest_;

  // What has gone out.
  std::uint64_t state_seq_ = 0;
  std::uint64_t generation_ = 0;
  std::vector<int> reported_;  // threat ids written

  // Replans.
  std::uint32_t requested_ = 0;  // the highest replan_request_id seen in a command
  std::uint32_t recorded_ = 0;   // replan requests recorded (in id order)
  std::map<std::uint32_t, double> requested_at_;  // by id: the mission time of the command that carried it first

  Mode end_mode_ = Mode::idle;
  long fallbacks_ = 0;
  bool interrupted_ = false;
  std::string early_end_;  // why the loop ended the flight itself
};

std::optional<Command> command_of(const hexnav_msg_VelocityCommand& m) {
  const auto mode = executive::adapter::from_msg(m.mode);
  const auto reason = executive::adapter::from_msg(m.reason);
  if (!mode || !reason) return std::nullopt;
  Command c;
  c.seq = m.seq;
  c.state_seq = m.state_seq;
  c.tick = m.tick;
  c.rates = {m.v_mps, m.omega_radps};
  c.mode = *mode;
  c.reason = *reason;
  c.subpath = m.subpath;
  c.plan_id = m.plan_id;
  c.replan_request_id = m.replan_request_id;
  c.fallback = m.fallback;
  c.cycle_us = m.cycle_us;
  return c;
}

void Mission::pump() {
  paths_.take_each([&](const hexnav_msg_GlobalPath& g, const dds_sample_info_t& info) {
    if (!info.valid_data || g.vehicle_id != o_.vehicle_id || g.mission_id != o_.mission_id) return;
    PathAnswer a;
    a.status = g.status;
    a.reason = g.reason;
    a.runtime_ms = g.runtime_ms;
    a.cells.reserve(g.cells._length);
    for (uint32_t i = 0; i < g.cells._length; ++i) a.cells.push_back({g.cells._buffer[i].row, g.cells._buffer[i].col});
    plan_seen_ = std::max(plan_seen_, g.plan_id);
    answers_[g.plan_id] = std::move(a);
  });
  requests_.take_each([&](const hexnav_msg_ReplanRequest& r, const dds_sample_info_t& info) {
    if (!info.valid_data || r.vehicle_id != o_.vehicle_id || r.mission_id != o_.mission_id) return;
    RequestInfo ri;
    ri.reason = executive::adapter::from_msg(r.reason).value_or(Reason::none);
    ri.from_m = {r.from_m.x_m, r.from_m.y_m};
    requests_seen_[r.request_id] = ri;
  });
  status_.take_each([&](const hexnav_msg_ExecutiveStatus& s, const dds_sample_info_t& info) {
    if (!info.valid_data || s.vehicle_id != o_.vehicle_id) return;
    status_seen_ = true;
    status_mission_ = s.mission_id;
    status_plan_ = s.plan_id;
    if (s.mission_id != o_.mission_id) return;
    stats_.have_status = true;
    stats_.exec_sync_timeouts = s.sync_timeouts;
    stats_.exec_stale_ticks = s.stale_ticks;
    stats_.exec_rejected_states = s.rejected_states;
    stats_.exec_rejected_threats = s.rejected_threats;
    stats_.exec_rejected_paths = s.rejected_paths;
    stats_.exec_realtime_sched = s.realtime_sched;
  });
  commands_.take_each([&](const hexnav_msg_VelocityCommand& m, const dds_sample_info_t& info) {
    if (!info.valid_data || m.vehicle_id != o_.vehicle_id) return;
    const std::optional<Command> c = command_of(m);
    if (!c) {
      ++stats_.ignored_commands;
      return;
    }
    if (o_.mode == ClockMode::lockstep) {
      if (awaiting_tick_ >= 0 && c->tick == static_cast<std::uint64_t>(awaiting_tick_)) {
        tick_command_ = c;
      } else if (awaiting_tick_ >= 0) {
        ++stats_.ignored_commands;  // a late answer to a tick that timed out
      }
    } else {
      newest_ = c;  // samples come in the executive's order: the last is the newest
    }
  });
}

void Mission::send_mission() {
  Sample<hexnav_msg_MissionRequest> r;
  r->vehicle_id = o_.vehicle_id;
  r->stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  r->mission_id = o_.mission_id;
  r->seed = o_.seed;
  r->algorithm = to_msg(o_.algo);
  if (o_.field_form) {
    set_scenario_fields(*r, scenario_);
  } else {
    set_scenario_yaml(*r, yaml_, scenario_.source);
  }
  check(missions_.write(*r), "write MissionRequest");
}

SimOutcome Mission::startup() {
  SimOutcome out;
  log("mission " + std::to_string(o_.mission_id) + " (" + scenario_.name + ", seed " + std::to_string(o_.seed) + ", " +
      to_string(o_.algo) + ") for vehicle " + std::to_string(o_.vehicle_id) + " on DDS domain " + std::to_string(o_.domain) + " (" +
      config_description() + ")");
  send_mission();
  log("waiting for the initial plan (up to " + std::to_string(static_cast<long>(o_.start_timeout_s)) + " s)");
  if (!wait_for(Clock::now() + seconds(o_.start_timeout_s), [&] { return answers_.count(1) > 0; })) {
    out.error = stopped() ? "interrupted while waiting for the initial plan"
                          : "no plan for mission " + std::to_string(o_.mission_id) + " within " + std::to_string(static_cast<long>(o_.start_timeout_s)) +
                                " s (is hexnav-mission-planner running on DDS domain " + std::to_string(o_.domain) + "?)";
    return out;
  }
  const PathAnswer& a = answers_.at(1);
  if (a.status == hexnav_msg_PLAN_REJECTED) {
    out.exit_code = 2;
    out.error = "mission " + std::to_string(o_.mission_id) + " rejected by the mission planner: " + a.reason;
    return out;
  }
  if (a.status != hexnav_msg_PLAN_OK || a.cells.empty()) {
    out.error = scenario_.source + ": the global planner found no path: " + a.reason;
    return out;
  }
  const Map& map = scenario_.map;
  if (auto ok = validate_path(map, a.cells, scenario_.start, scenario_.goal); !ok) {
    out.error = "the mission planner's initial plan is not a path of the scenario: " + ok.error().to_string();
    return out;
  }
  rec_.set_plan(a.cells, a.runtime_ms);
  log("plan 1: " + std::to_string(a.cells.size()) + " cells, " + std::to_string(rec_.key_nodes().size()) + " key nodes, planned in " +
      std::to_string(static_cast<long>(a.runtime_ms)) + " ms; waiting for the executive");
  if (!wait_for(Clock::now() + seconds(o_.start_timeout_s), [&] { return executive_ready(); })) {
    out.error = stopped() ? "interrupted while waiting for the executive"
                          : "no executive ready for mission " + std::to_string(o_.mission_id) + " within " +
                                std::to_string(static_cast<long>(o_.start_timeout_s)) +
                                " s (an ExecutiveStatus of this mission with plan_id >= 1, and readers of the clock and the "
                                "state; is hexnav-executive running on DDS domain " +
                                std::to_string(o_.domain) + "?)";
    return out;
  }
  log(std::string("executive ready: flying in ") + to_string(o_.mode) +
      (o_.mode == ClockMode::realtime ? " at " + std::to_string(o_.speed) + "x" : ""));
  out.exit_code = 0;
  return out;
}

std::uint64_t Mission::publish_tick(long k, double t, const VehicleState& s) {
  rec_.popups_due(t, s.position_m, [&](int i, const Popup& p) {
    hexnav_msg_ThreatReport r{};
    r.threat_id = i;
    r.stamp_ns = to_ns(t);
    set_bounded(r.name, p.name);
    r.center_m = {p.center_m.x, p.center_m.y};
    r.radius_m = p.radius_m;
    r.generation = ++generation_;
    threats_.write(r);
    reported_.push_back(i);
    ++stats_.threat_reports;
  });
  std::uint64_t seq = 0;
  if (o_.withholds(t)) {
    ++stats_.withheld_states;
  } else {
    hexnav_msg_VehicleState m{};
    m.vehicle_id = o_.vehicle_id;
    m.stamp_ns = to_ns(t);
    m.seq = seq = ++state_seq_;
    m.x_m = s.position_m.x;
    m.y_m = s.position_m.y;
    m.heading_rad = s.heading_rad;
    m.v_mps = s.v_mps;
    m.omega_radps = s.omega_radps;
    states_.write(m);
  }
  pump();  // the latest plan_id seen goes into the clock
  write_clock(k, t, hexnav_msg_SIM_RUNNING, seq);
  ++stats_.ticks;
  return seq;
}

void Mission::write_clock(long k, double t, hexnav_msg_SimState state, std::uint64_t state_seq) {
  hexnav_msg_SimClock c{};
  c.vehicle_id = o_.vehicle_id;
  c.stamp_ns = to_ns(t);
  c.tick = static_cast<std::uint64_t>(k);
  c.period_ns = to_ns(rec_.period_s());
  c.mode = o_.mode == ClockMode::lockstep ? hexnav_msg_CLOCK_MODE_LOCKSTEP : hexnav_msg_CLOCK_MODE_REALTIME;
  c.speed = o_.mode == ClockMode::lockstep ? 0.0 : o_.speed;
  c.state = state;
  c.mission_id = o_.mission_id;
  c.state_seq = state_seq;
  c.threat_generation = generation_;
  c.plan_id = plan_seen_;
  clocks_.write(c);
}

void Mission::record_replan(std::uint32_t id, double t) {
  flight::ReplanEvent ev;
  ev.t_s = t;
  if (const auto r = requests_seen_.find(id); r != requests_seen_.end()) {
    ev.reason = r->second.reason;
    // As the planner does (planner::replan_around): the cell under the vehicle, when free.
    const auto cell = scenario_.map.grid().cell_at(r->second.from_m);
    if (cell && scenario_.map.is_free(*cell)) ev.from = *cell;
  }
  if (const auto a = answers_.find(1 + id); a != answers_.end()) {
    ev.planner_ms = a->second.runtime_ms;
    if (a->second.status == hexnav_msg_PLAN_OK && !a->second.cells.empty()) {
      ev.ok = true;
      ev.cells = a->second.cells;
    } else {
      ev.message = a->second.reason;
    }
  } else {
    ev.message = "no answer before the flight ended";
  }
  rec_.replan(std::move(ev));
  recorded_ = id;
}

void Mission::fly_lockstep(VehicleModel& vehicle, long steps) {
  const double dt = rec_.period_s();
  std::vector<double> latency;
  latency.reserve(static_cast<std::size_t>(std::min<long>(steps, 2'000'000)));
  Command cmd;  // before the first command: at rest, idle
  int in_a_row = 0;
  for (long k = 0; k < steps; ++k) {
    if (stopped()) {
      interrupted_ = true;
      break;
    }
    const double t = static_cast<double>(k) * dt;
    awaiting_tick_ = k;
    tick_command_.reset();
    publish_tick(k, t, vehicle.state());
    const auto t0 = Clock::now();
    const bool got = wait_for(t0 + seconds(o_.step_timeout_s), [&] { return tick_command_.has_value(); });
    if (got) {
      latency.push_back(us_since(t0));
      in_a_row = 0;
      cmd = *tick_command_;
      ++stats_.commands;
      fallbacks_ += cmd.fallback ? 1 : 0;
      rec_.cycle(cmd.cycle_us);
    } else if (stopped()) {
      interrupted_ = true;
      break;
    } else {
      ++stats_.step_timeouts;
      log("tick " + std::to_string(k) + " (t " + std::to_string(t) + " s): no command within " + std::to_string(o_.step_timeout_s) +
          " s; flying the previous one (" + std::to_string(in_a_row + 1) + " in a row)");
      if (++in_a_row >= 3) {
        early_end_ = "executive not responding";
        break;
      }
    }
    awaiting_tick_ = -1;

    // A new replan request: simulated time stands still until the planner's answer is in.
    const bool new_request = got && cmd.replan_request_id > requested_;
    if (new_request) {
      for (std::uint32_t id = requested_ + 1; id <= cmd.replan_request_id; ++id) {
        ++stats_.plan_waits;
        const auto w0 = Clock::now();
        bool answered = wait_for(w0 + seconds(o_.plan_timeout_s), [&] { return answers_.count(1 + id) > 0; });
        // The request itself comes on another writer: give it a moment when the answer overtook it.
        if (answered) wait_for(Clock::now() + std::chrono::seconds(2), [&] { return requests_seen_.count(id) > 0; });
        stats_.plan_wait_ms += us_since(w0) / 1000.0;
        if (!answered) {
          if (stopped()) {
            interrupted_ = true;
          } else {
            early_end_ = "planner not responding (no answer to replan request " + std::to_string(id) + " within " +
                         std::to_string(static_cast<long>(o_.plan_timeout_s)) + " s)";
          }
          break;
        }
        requested_at_[id] = t;
        record_replan(id, t);
      }
      requested_ = cmd.replan_request_id;
      if (interrupted_ || !early_end_.empty()) break;
    }

    end_mode_ = cmd.mode;
    if (rec_.decided(t, cmd.mode, cmd.subpath)) break;
    const Vec2 before = vehicle.state().position_m;
    vehicle.step(cmd.rates, dt);
    const flight::StepRecord step{cmd.subpath, cmd.mode, cmd.reason, cmd.fallback, cmd.cycle_us};
    if (rec_.flown(t, before, vehicle.state(), step)) break;
  }
  stats_.latency_us = percentiles(std::move(latency));
}

void Mission::fly_realtime(VehicleModel& vehicle, long steps) {
  const double dt = rec_.period_s();
  const auto period_ns = static_cast<std::int64_t>(std::llround(dt / o_.speed * 1e9));
  // The default timer slack (50 us) would be most of the wake-up jitter.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  std::vector<double> jitter, work;
  jitter.reserve(static_cast<std::size_t>(std::min<long>(steps, 2'000'000)));
  work.reserve(jitter.capacity());
  Command cmd;
  std::uint64_t flown_seq = 0;
  // The simulated world keeps pace with the wall: periods missed by a slow tick are flown at once.
  rt::PeriodicDeadline pacer(period_ns, rt::OverrunPolicy::catch_up);
  pacer.start(rt::monotonic_ns());
  auto last_new_command = Clock::now();
  for (long k = 0;; ++k) {
    const rt::Release r = pacer.wait();
    if (k > 0) jitter.push_back(static_cast<double>(std::llabs(r.jitter_ns())) / 1000.0);
    if (stopped()) {
      interrupted_ = true;
      break;
    }
    pump();
    if (k > 0) {
      // The period [t_prev, t_prev + dt] is flown with the newest command.
      const double t_prev = static_cast<double>(k - 1) * dt;
      if (newest_ && newest_->seq != flown_seq) {
        cmd = *newest_;
        flown_seq = cmd.seq;
        ++stats_.commands;
        fallbacks_ += cmd.fallback ? 1 : 0;
        rec_.cycle(cmd.cycle_us);
        last_new_command = Clock::now();
        for (std::uint32_t id = requested_ + 1; id <= cmd.replan_request_id; ++id) requested_at_[id] = t_prev;
        requested_ = std::max(requested_, cmd.replan_request_id);
      } else if (Clock::now() - last_new_command > seconds(o_.step_timeout_s)) {
        early_end_ = "executive not responding";
        break;
      }
      // Replan answers come when they come; they are recorded in request order.
      while (recorded_ < requested_ && answers_.count(recorded_ + 2) > 0) record_replan(recorded_ + 1, requested_at_[recorded_ + 1]);
      end_mode_ = cmd.mode;
      if (rec_.decided(t_prev, cmd.mode, cmd.subpath)) break;
      const Vec2 before = vehicle.state().position_m;
      vehicle.step(cmd.rates, dt);
      const flight::StepRecord step{cmd.subpath, cmd.mode, cmd.reason, cmd.fallback, cmd.cycle_us};
      if (rec_.flown(t_prev, before, vehicle.state(), step)) break;
      if (k >= steps) break;  // the time limit: periods 0 .. steps - 1 flown
    }
    publish_tick(k, static_cast<double>(k) * dt, vehicle.state());
    const std::int64_t done = rt::monotonic_ns();
    work.push_back(static_cast<double>(done - r.wake_ns) / 1000.0);
    pacer.finish(done);
  }
  stats_.overruns = static_cast<long>(pacer.overruns());
  while (recorded_ < requested_) record_replan(recorded_ + 1, requested_at_[recorded_ + 1]);
  stats_.jitter_us = percentiles(std::move(jitter));
  stats_.work_us = percentiles(std::move(work));
}

void Mission::finish_dds() {
  // The threats are gone with the mission; then the clock says it is over.
  for (int id : reported_) {
    hexnav_msg_ThreatReport key{};
    key.threat_id = id;
    threats_.dispose(key);
  }
  write_clock(stats_.ticks, static_cast<double>(stats_.ticks) * rec_.period_s(), hexnav_msg_SIM_FINISHED, 0);
  // Let reliable readers have them before the writers go with the process.
  dds_wait_for_acks(threats_.handle(), DDS_SECS(1));
  dds_wait_for_acks(clocks_.handle(), DDS_SECS(1));
}

SimOutcome Mission::run() {
  const auto wall0 = Clock::now();
  SimOutcome out = startup();
  if (out.exit_code != 0 || !out.error.empty()) {
    if (out.exit_code == 0) out.exit_code = 1;
    out.dds = stats_;
    return out;
  }
  const VehicleState init = rec_.take_off_state();
  VehicleModel vehicle(config_.limits, init);
  const long steps = rec_.max_ticks(o_.max_time_s);
  rec_.start(init, steps);
  if (o_.mode == ClockMode::lockstep) {
    fly_lockstep(vehicle, steps);
  } else {
    fly_realtime(vehicle, steps);
  }
  if (interrupted_) early_end_ = "interrupted";
  if (!early_end_.empty()) rec_.end(early_end_);
  finish_dds();
  pump();

  flight::FlightEnd end;
  end.end_mode = end_mode_;
  end.replans = static_cast<int>(requested_);
  end.idwa.cycles = static_cast<std::uint64_t>(stats_.commands);
  end.idwa.fallbacks = static_cast<std::uint64_t>(fallbacks_);
  end.exec.stale_ticks = stats_.exec_stale_ticks;
  end.exec.rejected_paths = stats_.exec_rejected_paths;
  end.exec.rejected_threats = stats_.exec_rejected_threats;
  end.exec.replans_requested = requested_;
  end.vehicle_clamps = vehicle.clamped_commands();
  end.wall_start = wall0;
  out.result = rec_.finish(end);
  out.dds = stats_;
  out.error = early_end_;
  out.exit_code = out.result->reached && out.result->violations == 0 && early_end_.empty() ? 0 : 1;
  return out;
}

}  // namespace

SimOutcome run_mission(const SimOptions& options, const Scenario& scenario, const std::string& yaml,
                       const executive::ExecutiveConfig& config, const Log& log, const std::atomic<bool>* stop) {
  SimOptions o = options;
  if (o.mission_id == 0) o.mission_id = derive_mission_id();
  Mission m(o, scenario, yaml, config, log, stop);
  return m.run();
}

}  // namespace hexnav::hil
