#include "hexnav/hil/fleet_mission.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>

#include "hexnav/common/path.hpp"
#include "hexnav/dds/config.hpp"
#include "hexnav/hil/clock.hpp"
#include "hexnav/hil/ground_station.hpp"
#include "hexnav/hil/sensors.hpp"
#include "hexnav/hil/sim_clock.hpp"
#include "hexnav/hil/topics.hpp"
#include "hexnav/hil/vehicle.hpp"
#include "hexnav/mission_planner/fleet.hpp"

namespace hexnav::hil {

using namespace hexnav::dds;

namespace {

using Clock = std::chrono::steady_clock;
Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

// One vehicle of the fleet: its options (vehicle_id) and its roles; its record, model state and
// launch are the flight loop's (`v`). Members in this order: the roles keep references to
// `opts`; slots never move (unique_ptr).
struct Slot {
  Slot(const SimTopics& t, const SimOptions& o, const Scenario& s, const executive::ExecutiveConfig& c)
      : opts(o),
        ground(t, opts),
        // Lockstep: each state in its vehicle's partition, read by its own executive only (the
        // others have it in their clocks, SimClock.sky); real time: every executive reads it.
        vehicle(t, opts, true_limits_or_believed(s, c.limits),
                o.mode == ClockMode::lockstep ? Vehicle::StateReaders::own_executive : Vehicle::StateReaders::everyone),
        // Each clock in its vehicle's partition (plain): only its own executive receives it.
        clock(t, opts, c.idwa.control_period_s, fleet_clock_partition(opts.vehicle_id)) {}
  SimOptions opts;
  GroundStation ground;
  Vehicle vehicle;
  SimClockWriter clock;
  flight::LoopVehicle* v = nullptr;
  std::uint64_t state_seq = 0;
};

class FleetMission final : private ClockedFlight {
 public:
  FleetMission(const SimOptions& o, const Scenario& s, const executive::ExecutiveConfig& c, const Log& log,
               const std::atomic<bool>* stop)
      : o_(o),
        scenario_(s),
        config_(c),
        log_(log),
        stop_(stop),
        domain_(o.open_domain ? open_domain(o.domain) : std::nullopt),
        topics_(o.domain),
        sensors_(topics_, o.source_id),
        ws_(topics_.participant),
        loop_(s.separation_m, [this](const std::string& line) { this->log(line); }) {
    for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
      SimOptions vo = o;
      vo.vehicle_id = static_cast<std::uint32_t>(s.vehicles[i].id);
      auto slot = std::make_unique<Slot>(topics_, vo, s, c);
      slot->v = &loop_.add(std::make_unique<flight::LoopVehicle>(s, i, c, o.popup_guard_m, flight::FlightOptions{}.hold_settle_s,
                                                                 slot->vehicle.model()));
      slot->v->seed = planner::member_seed(o.seed, i);
      slot->ground.attach(ws_);
      slot->vehicle.attach(ws_);
      slots_.push_back(std::move(slot));
    }
  }

  FleetOutcome run();

 private:
  // ClockedFlight: what the clocks call, vehicle i being slot i.
  void take() override {
    for (auto& s : slots_) {
      s->ground.take();
      s->vehicle.take();
    }
  }
  void wait_data(std::chrono::nanoseconds max) override { ws_.wait(max.count()); }
  void publish_tick(long k, double t) override;
  // Lockstep: the tick again (its answers are overdue): every airborne vehicle's state (its
  // executive may lack it) and the clocks not yet answered.
  void resend_tick() override;
  void expect_tick(std::size_t i, long local) override { slots_[i]->vehicle.expect_tick(local); }
  const std::optional<Command>& tick_command(std::size_t i) const override { return slots_[i]->vehicle.tick_command(); }
  const std::optional<Command>& newest_command(std::size_t i) const override { return slots_[i]->vehicle.newest_command(); }
  bool answered(std::size_t i, std::uint32_t id) const override { return slots_[i]->ground.answered(id); }
  bool request_seen(std::size_t i, std::uint32_t id) const override { return slots_[i]->ground.request(id) != nullptr; }
  void record_replan(std::size_t i, std::uint32_t id, double t) override {
    slots_[i]->v->rec.replan(slots_[i]->ground.replan_event(id, t, scenario_.map));
  }
  bool deadline_missed(std::size_t i) override { return slots_[i]->vehicle.deadline_missed(); }
  // The vehicle has left the sky: its state instance disposed.
  void landed(std::size_t i) override { slots_[i]->vehicle.land(); }

  bool stopped() const { return stop_ != nullptr && stop_->load(); }
  void log(const std::string& line) const {
    if (log_) log_(line);
  }
  int executives() const { return static_cast<int>(slots_.size()); }
  bool ready(const Slot& s) const {
    // Plain, a vehicle's clock reaches its own executive only (dds::fleet_clock_partition).
    const int clock_readers = fleet_clock_partition(s.opts.vehicle_id).empty() ? executives() : 1;
    // Lockstep, a vehicle's state reaches its own executive only (dds::fleet_state_partition).
    const int state_readers = o_.mode == ClockMode::lockstep ? 1 : executives();
    return s.ground.executive_has_plan() && s.vehicle.connected(state_readers) && s.clock.readers() >= clock_readers;
  }
  std::string who(const Slot& s) const { return "vehicle " + std::to_string(s.v->id); }

  FleetOutcome startup();
  DdsStats stats(const ClockRun& run);

  const SimOptions& o_;
  const Scenario& scenario_;
  const executive::ExecutiveConfig& config_;
  const Log& log_;
  const std::atomic<bool>* stop_;

  std::optional<Domain> domain_;
  SimTopics topics_;
  Sensors sensors_;
  WaitSet ws_;
  flight::FlightLoop loop_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::set<int> reported_;
  std::vector<int> shared_cells_;
  std::vector<hexnav_msg_SkyVehicle> sky_;  // scratch: one vehicle's others in the sky
  long resent_requests_ = 0;                 // start-up: mission requests written again
};

FleetOutcome FleetMission::startup() {
  FleetOutcome out;
  log("fleet mission " + std::to_string(o_.mission_id) + " (" + scenario_.name + ", " + std::to_string(slots_.size()) + " vehicles, seed " +
      std::to_string(o_.seed) + ", " + to_string(o_.algo) + ") on DDS domain " + std::to_string(o_.domain) + " (" + config_description() + ")");
  for (auto& s : slots_) s->ground.send_mission(scenario_);
  log("waiting for the initial plans (up to " + std::to_string(static_cast<long>(o_.start_timeout_s)) + " s)");
  const auto all_planned = [&] {
    return std::all_of(slots_.begin(), slots_.end(), [](const auto& s) { return s->ground.answer(1) != nullptr; });
  };
  // Each request still unanswered is written again every second (clock.hpp wait_for_repeating).
  const auto resend_unplanned = [&] {
    for (auto& s : slots_) {
      if (s->ground.answer(1) != nullptr) continue;
      if (++resent_requests_ == 1) log("no answer yet: writing the unanswered mission requests again every second");
      s->ground.send_mission(scenario_);
    }
  };
  if (!wait_for_repeating(*this, stop_, Clock::now() + seconds(o_.start_timeout_s), all_planned, resend_unplanned)) {
    out.error = stopped() ? "interrupted while waiting for the initial plans"
                          : "no plan for every vehicle of mission " + std::to_string(o_.mission_id) + " within " +
                                std::to_string(static_cast<long>(o_.start_timeout_s)) + " s (is hexnav-mission-planner running on DDS domain " +
                                std::to_string(o_.domain) + "?)";
    return out;
  }
  const Grid& grid = scenario_.map.grid();
  planner::FleetPlanOptions po;
  po.speed_mps = config_.limits.v_max_mps;
  po.separation_m = scenario_.separation_m;
  const double window = planner::share_window_s(grid, po);
  std::vector<std::vector<planner::TimedCell>> timed;
  for (auto& s : slots_) {
    const PathAnswer& a = *s->ground.answer(1);
    if (const PlanProblem p = initial_plan_problem(a, s->v->scenario, o_.mission_id); !p.ok()) {
      out.exit_code = p.exit_code;
      out.error = who(*s) + ": " + p.message;
      return out;
    }
    s->v->rec.set_plan(a.cells, a.runtime_ms, a.gap_pct, a.flown, a.flown_why, a.optimum_turns);
    // Cells shared with earlier vehicles at similar times, as plan_fleet counts them.
    const auto mine = planner::timed_cells(grid, a.cells, s->v->launch_s, po.speed_mps);
    shared_cells_.push_back(static_cast<int>(planner::shared_cells(mine, timed, window).size()));
    timed.push_back(mine);
  }
  log("plans in; waiting for " + std::to_string(slots_.size()) + " executives");
  const auto all_ready = [&] { return std::all_of(slots_.begin(), slots_.end(), [&](const auto& s) { return ready(*s); }); };
  // Readiness includes matched readers, which wake no waitset: looked at every millisecond.
  // An executive not ready may lack its request: written again every second until it is.
  const auto resend_unready = [&] {
    for (auto& s : slots_) {
      if (ready(*s)) continue;
      if (++resent_requests_ == 1) log("executives not ready yet: writing their mission requests again every second");
      s->ground.send_mission(scenario_);
    }
  };
  if (!wait_for_repeating(*this, stop_, Clock::now() + seconds(o_.start_timeout_s), all_ready, resend_unready, kStartResend,
                          std::chrono::milliseconds(1))) {
    std::string missing;
    for (auto& s : slots_) {
      if (!ready(*s)) missing += (missing.empty() ? "" : ", ") + std::to_string(s->v->id);
    }
    out.error = stopped() ? "interrupted while waiting for the executives"
                          : "no executive ready for vehicle(s) " + missing + " of mission " + std::to_string(o_.mission_id) + " within " +
                                std::to_string(static_cast<long>(o_.start_timeout_s)) +
                                " s (an ExecutiveStatus of the vehicle's mission with plan_id >= 1, and every executive reading "
                                "every vehicle's clock and state; is one hexnav-executive --vehicle-id ID per vehicle running on "
                                "DDS domain " +
                                std::to_string(o_.domain) + "?)";
    return out;
  }
  log(std::string("executives ready: flying the fleet in ") + to_string(o_.mode) +
      (o_.mode == ClockMode::realtime ? " at " + std::to_string(o_.speed) + "x" : ""));
  out.exit_code = 0;
  return out;
}

void FleetMission::publish_tick(long k, double t) {
  // The pop-ups due at t, by every airborne vehicle's schedule (each its own truth); each threat
  // is reported once (the first schedule that makes it appear), for every executive.
  for (auto& s : slots_) {
    if (!s->v->airborne) continue;
    s->v->rec.popups_due(t, s->vehicle.state().position_m, [&](int i, const Popup& p) {
      if (reported_.insert(i).second) sensors_.report(i, p, t);
    });
  }
  for (auto& s : slots_) {
    if (s->v->airborne) s->state_seq = s->vehicle.publish_state(s->v->tau(k));
  }
  // Each clock carries the others in the sky with the state written for each (lockstep): an
  // executive reads only its own vehicle's state sample.
  take();  // the latest plan_id seen goes into each clock
  const bool lockstep = o_.mode == ClockMode::lockstep;
  for (auto& s : slots_) {
    if (!s->v->airborne) continue;
    // Lockstep: the others in the sky and their states of this tick, which the executive flies
    // among (docs/dds.md#lockstep; hexnav fly's fleet: the airborne vehicles).
    sky_.clear();
    for (auto& other : slots_) {
      if (lockstep && other.get() != s.get() && other->v->airborne) {
        hexnav_msg_SkyVehicle v{};
        v.vehicle_id = other->opts.vehicle_id;
        if (const hexnav_msg_VehicleState* st = other->vehicle.written_state(); st != nullptr && other->state_seq != 0) {
          v.state_seq = st->seq;
          v.stamp_ns = st->stamp_ns;
          v.x_m = st->x_m;
          v.y_m = st->y_m;
          v.heading_rad = st->heading_rad;
          v.v_mps = st->v_mps;
          v.omega_radps = st->omega_radps;
        }
        sky_.push_back(v);
      }
    }
    const long local = s->v->local(k);
    s->clock.running(local, s->v->tau(k), {s->state_seq, sensors_.generation(), s->ground.newest_plan(), &sky_});
  }
}

void FleetMission::resend_tick() {
  for (int copy = 0; copy < 2; ++copy) {  // twice: the second brings the first past a loss (clock.hpp)
    for (auto& s : slots_) {
      if (s->v->airborne) s->vehicle.resend_state();
    }
    for (auto& s : slots_) {
      if (s->v->airborne && !s->vehicle.tick_command()) s->clock.resend();
    }
  }
}

DdsStats FleetMission::stats(const ClockRun& run) {
  DdsStats d;
  d.mode = o_.mode;
  d.speed = o_.mode == ClockMode::realtime ? o_.speed : 0.0;
  d.mission_id = o_.mission_id;
  d.vehicle_id = static_cast<std::uint32_t>(slots_.front()->v->id);
  d.domain = o_.domain;
  add_clock_run(d, run);
  d.threat_reports = sensors_.reports();
  d.rexmit_bytes_state = d.rexmit_bytes_clock = 0;
  d.have_status = true;
  for (auto& s : slots_) {
    const ExecutiveReport& e = s->ground.executive();
    d.ignored_commands += s->vehicle.ignored_commands();
    d.duplicate_commands += s->vehicle.duplicate_commands();
    d.rexmit_bytes_state += std::max(0LL, s->vehicle.state_rexmit_bytes());
    d.rexmit_bytes_clock += std::max(0LL, s->clock.rexmit_bytes());
    d.have_status = d.have_status && e.have_status;
    d.exec_sync_timeouts += e.sync_timeouts;
    d.exec_stale_ticks += e.stale_ticks;
    d.exec_rejected_states += e.rejected_states;
    d.exec_rejected_threats += e.rejected_threats;
    d.exec_rejected_paths += e.rejected_paths;
    d.exec_realtime_sched = d.exec_realtime_sched || e.realtime_sched;
    d.forged_statuses += e.forged;
  }
  return d;
}

FleetOutcome FleetMission::run() {
  const auto wall0 = Clock::now();
  FleetOutcome out = startup();
  if (out.exit_code != 0 || !out.error.empty()) {
    if (out.exit_code == 0) out.exit_code = 1;
    return out;
  }
  loop_.launch(o_.max_time_s);
  const ClockOptions co = clock_options(o_);
  const ClockRun run = o_.mode == ClockMode::lockstep ? run_lockstep(loop_, *this, co, log_, stop_) : run_realtime(loop_, *this, co, stop_);
  const std::string early_end = loop_.early_end();
  loop_.close();
  // The end: the threats are gone with the mission, every vehicle has landed, the clocks say so.
  sensors_.dispose_all();
  for (auto& s : slots_) {
    if (s->v->airborne) s->vehicle.land();
    s->clock.finished({0, sensors_.generation(), s->ground.newest_plan()});
  }
  sensors_.wait_for_acks(DDS_SECS(5));
  for (auto& s : slots_) s->clock.wait_for_acks(DDS_SECS(1));
  take();

  out.dds = stats(run);
  flight::FleetResult fr;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = *slots_[i];
    const flight::LoopVehicle& lv = *s.v;
    const ExecutiveReport& e = s.ground.executive();
    flight::FlightEnd end;
    end.end_mode = lv.end_mode;
    end.replans = static_cast<int>(lv.replans);
    end.idwa.cycles = static_cast<std::uint64_t>(lv.commands);
    end.idwa.fallbacks = static_cast<std::uint64_t>(lv.fallbacks);
    end.exec.stale_ticks = e.stale_ticks;
    end.exec.rejected_paths = e.rejected_paths;
    end.exec.rejected_threats = e.rejected_threats;
    end.exec.replans_requested = lv.replans;
    end.vehicle_clamps = s.vehicle.clamped_commands();
    end.wall_start = wall0;
    flight::FleetVehicleResult v;
    v.id = lv.id;
    v.launch_s = lv.launch_s;
    v.seed = lv.seed;
    v.give_ways = lv.give_ways;
    v.shared_cells = shared_cells_[i];
    v.flight = s.v->rec.finish(end);
    fr.vehicles.push_back(std::move(v));
  }
  flight::fill_truth(fr, loop_);
  fr.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - wall0).count();
  out.exit_code = fr.all_reached() && fr.violations() == 0 && fr.separation_violations == 0 && early_end.empty() ? 0 : 1;
  out.result = std::move(fr);
  out.error = early_end;
  return out;
}

}  // namespace

FleetOutcome run_fleet_mission(const SimOptions& options, const Scenario& scenario,
                               const executive::ExecutiveConfig& config, const Log& log, const std::atomic<bool>* stop) {
  SimOptions o = options;
  if (o.mission_id == 0) o.mission_id = derive_mission_id();
  FleetMission m(o, scenario, config, log, stop);
  return m.run();
}

}  // namespace hexnav::hil
