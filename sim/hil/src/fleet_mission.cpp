#include "hexnav/hil/fleet_mission.hpp"

#include <sys/prctl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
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
#include "hexnav/rt/periodic.hpp"
#include "hexnav/rt/realtime.hpp"

namespace hexnav::hil {

using namespace hexnav::dds;

namespace {

using Clock = std::chrono::steady_clock;
Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }
double us_since(Clock::time_point t0) { return std::chrono::duration<double, std::micro>(Clock::now() - t0).count(); }

// One vehicle of the fleet: its options (vehicle_id), its scenario (vehicle_scenario: its start
// and goal), its roles and its record. Members in this order: the roles keep references to
// `opts`, the recorder to `scenario`; slots never move (unique_ptr).
struct Slot {
  Slot(const SimTopics& t, const SimOptions& o, Scenario s, const executive::ExecutiveConfig& c)
      : opts(o),
        scenario(std::move(s)),
        rec(scenario, c, o.popup_guard_m, flight::FlightOptions{}.hold_settle_s),
        ground(t, opts),
        vehicle(t, opts, true_limits_or_believed(scenario, c.limits)),
        // Each clock in its vehicle's partition (plain): only its own executive receives it.
        clock(t, opts, rec.period_s(), fleet_clock_partition(opts.vehicle_id)) {}
  SimOptions opts;
  Scenario scenario;
  flight::FlightRecorder rec;
  GroundStation ground;
  Vehicle vehicle;
  SimClockWriter clock;

  int id = 0;
  double launch_s = 0.0;
  std::uint64_t seed = 0;
  long launch_tick = 0;
  long max_ticks = 0;
  bool launched = false;
  bool airborne = false;
  bool moved = false;
  Vec2 before;
  Command cmd;
  std::uint64_t state_seq = 0;
  std::uint32_t replans = 0;      // requests seen in its commands
  std::uint32_t recorded = 0;     // real time: replan events recorded
  std::map<std::uint32_t, double> requested_at;
  long commands = 0, fallbacks = 0, step_timeouts = 0, in_a_row = 0;
  // Standoffs it gave way in: its commands' turns into reason give_way (docs/executive.md#giving-way).
  std::uint64_t give_ways = 0;
  bool giving_way = false;
  void count_give_way() {
    const bool now = cmd.reason == executive::Reason::give_way;
    give_ways += now && !giving_way ? 1 : 0;
    giving_way = now;
  }
  // Real time: the command-loss fail-safe of this vehicle.
  std::uint64_t flown_seq = 0;
  Clock::time_point last_new_command{};
  bool failsafe = false;       // the fail-safe is engaged (until a new command comes)
  bool braking = false;        // flying the fail-safe's hold (logged once per event)
  bool held = false;
  double failsafe_since_s = 0.0;
  executive::Mode end_mode = executive::Mode::idle;

  long local(long k) const { return k - launch_tick; }
};

class FleetMission {
 public:
  FleetMission(const SimOptions& o, const Scenario& s, const std::string& yaml, const executive::ExecutiveConfig& c, const Log& log,
               const std::atomic<bool>* stop)
      : o_(o),
        scenario_(s),
        yaml_(yaml),
        config_(c),
        log_(log),
        stop_(stop),
        domain_(o.open_domain ? open_domain(o.domain) : std::nullopt),
        topics_(o.domain),
        sensors_(topics_, o.source_id),
        ws_(topics_.participant) {
    for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
      const FleetVehicle& v = s.vehicles[i];
      SimOptions vo = o;
      vo.vehicle_id = static_cast<std::uint32_t>(v.id);
      auto slot = std::make_unique<Slot>(topics_, vo, vehicle_scenario(s, i), c);
      slot->id = v.id;
      slot->launch_s = v.launch_s;
      slot->seed = planner::member_seed(o.seed, i);
      slot->ground.attach(ws_);
      slot->vehicle.attach(ws_);
      slots_.push_back(std::move(slot));
    }
  }

  FleetOutcome run();

 private:
  bool stopped() const { return stop_ != nullptr && stop_->load(); }
  void log(const std::string& line) const {
    if (log_) log_(line);
  }
  void take() {
    for (auto& s : slots_) {
      s->ground.take();
      s->vehicle.take();
    }
  }
  // slice: the longest wait between two looks (a matched count changing wakes no waitset).
  template <class Done>
  bool wait_until(Clock::time_point deadline, Done done, Clock::duration slice = kStopSlice) {
    for (;;) {
      take();
      if (done()) return true;
      if (stopped()) return false;
      const auto now = Clock::now();
      if (now >= deadline) return false;
      ws_.wait(std::chrono::duration_cast<std::chrono::nanoseconds>(std::min<Clock::duration>(deadline - now, slice)).count());
    }
  }
  int executives() const { return static_cast<int>(slots_.size()); }
  bool ready(const Slot& s) const {
    // Plain, a vehicle's clock reaches its own executive only (dds::fleet_clock_partition).
    const int clock_readers = fleet_clock_partition(s.opts.vehicle_id).empty() ? executives() : 1;
    return s.ground.executive_has_plan() && s.vehicle.connected(executives()) && s.clock.readers() >= clock_readers;
  }
  std::string who(const Slot& s) const { return "vehicle " + std::to_string(s.id); }

  FleetOutcome startup();
  // The pop-ups due at t, by every airborne vehicle's schedule (each its own truth); each threat
  // is reported once (the first schedule that makes it appear), for every executive.
  void sense(double t);
  void publish_states(long k, double dt);
  void publish_clocks(long k, double dt);
  // Lockstep: the tick again (its answers are overdue): every airborne vehicle's state (another
  // executive may lack it) and the clocks not yet answered.
  void resend_tick();
  // The vehicle has left the sky.
  void land(Slot& s, double end_t) {
    s.airborne = false;
    s.vehicle.land();
    mission_end_ = std::max(mission_end_, end_t);
  }
  // Flies period `local` of s (mission time t = k dt) with its command, or the fail-safe's hold.
  void fly(Slot& s, long local, double t, double dt, bool failsafe);
  void truth(double t, double dt);
  void run_lockstep(long end_tick, double dt);
  void run_realtime(long end_tick, double dt);

  const SimOptions& o_;
  const Scenario& scenario_;
  const std::string& yaml_;
  const executive::ExecutiveConfig& config_;
  const Log& log_;
  const std::atomic<bool>* stop_;

  std::optional<Domain> domain_;
  SimTopics topics_;
  Sensors sensors_;
  WaitSet ws_;
  std::vector<std::unique_ptr<Slot>> slots_;
  std::set<int> reported_;

  flight::FleetResult fr_;
  std::vector<flight::ClosestApproach> pairs_;
  std::vector<bool> met_;
  double mission_end_ = 0.0;
  double flown_until_ = 0.0;  // the end of the last period any vehicle flew (mission time)
  long ticks_ = 0;
  std::vector<double> latency_;
  std::vector<double> jitter_, work_;
  long overruns_ = 0;
  long plan_waits_ = 0;
  long resends_ = 0;
  ResendPace pace_{ClockOptions{}};
  std::vector<hexnav_msg_SkyVehicle> sky_;  // scratch: one vehicle's others in the sky
  double plan_wait_ms_ = 0.0;
  long failsafe_events_ = 0, failsafe_ticks_ = 0;
  std::vector<double> failsafe_engage_ms_, failsafe_brake_s_;
  std::string early_end_;
  bool interrupted_ = false;
};

FleetOutcome FleetMission::startup() {
  FleetOutcome out;
  log("fleet mission " + std::to_string(o_.mission_id) + " (" + scenario_.name + ", " + std::to_string(slots_.size()) + " vehicles, seed " +
      std::to_string(o_.seed) + ", " + to_string(o_.algo) + ") on DDS domain " + std::to_string(o_.domain) + " (" + config_description() + ")");
  for (auto& s : slots_) s->ground.send_mission(scenario_, yaml_);
  log("waiting for the initial plans (up to " + std::to_string(static_cast<long>(o_.start_timeout_s)) + " s)");
  const auto all_planned = [&] {
    return std::all_of(slots_.begin(), slots_.end(), [](const auto& s) { return s->ground.answer(1) != nullptr; });
  };
  if (!wait_until(Clock::now() + seconds(o_.start_timeout_s), all_planned)) {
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
    if (const PlanProblem p = initial_plan_problem(a, s->scenario, o_.mission_id); !p.ok()) {
      out.exit_code = p.exit_code;
      out.error = who(*s) + ": " + p.message;
      return out;
    }
    s->rec.set_plan(a.cells, a.runtime_ms, a.gap_pct, a.flown, a.flown_why, a.optimum_turns);
    // Cells shared with earlier vehicles at similar times, as plan_fleet counts them.
    const auto mine = planner::timed_cells(grid, a.cells, s->launch_s, po.speed_mps);
    fr_.vehicles.emplace_back();
    fr_.vehicles.back().shared_cells = static_cast<int>(planner::shared_cells(mine, timed, window).size());
    timed.push_back(mine);
  }
  log("plans in; waiting for " + std::to_string(slots_.size()) + " executives");
  const auto all_ready = [&] { return std::all_of(slots_.begin(), slots_.end(), [&](const auto& s) { return ready(*s); }); };
  // Readiness includes matched readers, which wake no waitset: looked at every millisecond.
  if (!wait_until(Clock::now() + seconds(o_.start_timeout_s), all_ready, std::chrono::milliseconds(1))) {
    std::string missing;
    for (auto& s : slots_) {
      if (!ready(*s)) missing += (missing.empty() ? "" : ", ") + std::to_string(s->id);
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

void FleetMission::sense(double t) {
  for (auto& s : slots_) {
    if (!s->airborne) continue;
    s->rec.popups_due(t, s->vehicle.state().position_m, [&](int i, const Popup& p) {
      if (reported_.insert(i).second) sensors_.report(i, p, t);
    });
  }
}

void FleetMission::publish_states(long k, double dt) {
  for (auto& s : slots_) {
    if (s->airborne) s->state_seq = s->vehicle.publish_state(static_cast<double>(s->local(k)) * dt);
  }
}

void FleetMission::publish_clocks(long k, double dt) {
  take();  // the latest plan_id seen goes into each clock
  const bool lockstep = o_.mode == ClockMode::lockstep;
  for (auto& s : slots_) {
    if (!s->airborne) continue;
    const long local = s->local(k);
    s->vehicle.expect_tick(lockstep ? local : -1);
    // Lockstep: the others in the sky and their states of this tick, which the executive waits
    // for and flies among (docs/dds.md#lockstep; hexnav fly's fleet: the airborne vehicles).
    sky_.clear();
    for (auto& other : slots_) {
      if (lockstep && other.get() != s.get() && other->airborne) {
        hexnav_msg_SkyVehicle v{};
        v.vehicle_id = other->opts.vehicle_id;
        v.state_seq = other->state_seq;
        sky_.push_back(v);
      }
    }
    s->clock.running(local, static_cast<double>(local) * dt, {s->state_seq, sensors_.generation(), s->ground.newest_plan(), &sky_});
  }
}

void FleetMission::resend_tick() {
  for (auto& s : slots_) {
    if (s->airborne) s->vehicle.resend_state();
  }
  for (auto& s : slots_) {
    if (s->airborne && !s->vehicle.tick_command()) s->clock.resend();
  }
}

void FleetMission::fly(Slot& s, long local, double t, double dt, bool failsafe) {
  const double tau = static_cast<double>(local) * dt;
  s.before = s.vehicle.state().position_m;
  if (!failsafe) {
    s.braking = false;
    s.vehicle.fly(s.cmd.rates, dt);
    s.moved = true;
    const flight::StepRecord step{s.cmd.subpath, s.cmd.mode, s.cmd.reason, s.cmd.fallback, s.cmd.cycle_us};
    if (s.rec.flown(tau, s.before, s.vehicle.state(), step) || local + 1 >= s.max_ticks) land(s, t + dt);
    return;
  }
  if (!s.braking) {
    s.braking = true;
    s.held = false;
    s.failsafe_since_s = tau;
    log(who(s) + ", t " + std::to_string(tau) + " s: no command within the deadline: the vehicle brakes to a hold");
  }
  s.vehicle.fly(s.vehicle.failsafe_rates(dt), dt);
  s.moved = true;
  if (!s.held && s.vehicle.state().v_mps <= s.vehicle.limits().v_min_mps + 1e-6) {
    s.held = true;
    failsafe_brake_s_.push_back(tau + dt - s.failsafe_since_s);
  }
  const flight::StepRecord step{s.cmd.subpath, executive::Mode::holding, executive::Reason::none, false, 0.0};
  if (s.rec.flown(tau, s.before, s.vehicle.state(), step) || local + 1 >= s.max_ticks) land(s, t + dt);
}

void FleetMission::truth(double t, double dt) {
  flown_until_ = std::max(flown_until_, t + dt);
  // Every pair that flew this period, at the closest approach of their segments (hexnav fly's rule).
  const std::size_t n = slots_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!slots_[i]->moved) continue;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!slots_[j]->moved) continue;
      const Vec2 a0 = slots_[i]->before, a1 = slots_[i]->vehicle.state().position_m;
      const Vec2 b0 = slots_[j]->before, b1 = slots_[j]->vehicle.state().position_m;
      double u = 0.0;
      const double d = flight::FleetTruth::closest_approach(a0, a1, b0, b1, &u);
      fr_.min_separation_m = std::min(fr_.min_separation_m, d);
      if (d < scenario_.separation_m) ++fr_.separation_violations;
      flight::ClosestApproach& c = pairs_[i * n + j];
      met_[i * n + j] = true;
      if (d < c.distance_m) c = {slots_[i]->id, slots_[j]->id, t + u * dt, d, a0 + (a1 - a0) * u, b0 + (b1 - b0) * u};
    }
  }
}

void FleetMission::run_lockstep(long end_tick, double dt) {
  for (long k = 0; k < end_tick; ++k) {
    if (stopped()) {
      interrupted_ = true;
      break;
    }
    const double t = static_cast<double>(k) * dt;
    bool any = false;
    for (auto& s : slots_) {
      if (!s->launched && k >= s->launch_tick) s->launched = s->airborne = true;
      s->moved = false;
      any = any || s->airborne || !s->launched;
    }
    if (!any) break;
    sense(t);
    const auto t0 = Clock::now();
    publish_states(k, dt);
    // Each clock names the others in the sky with the state seq written for each: an executive
    // steps once it has them (DDS orders samples per writer only, and each vehicle has its own).
    publish_clocks(k, dt);
    ++ticks_;
    const auto all_in = [&] {
      return std::all_of(slots_.begin(), slots_.end(), [](const auto& s) { return !s->airborne || s->vehicle.tick_command().has_value(); });
    };
    const bool got_all = wait_resending([&](Clock::time_point until) { return wait_until(until, all_in); }, stop_, pace_, t0,
                                        t0 + seconds(o_.step_timeout_s), resends_, [&] { resend_tick(); });
    if (got_all) latency_.push_back(us_since(t0));
    if (!got_all && stopped()) {
      interrupted_ = true;
      break;
    }
    for (auto& sp : slots_) {
      Slot& s = *sp;
      if (!s.airborne) continue;
      const double tau = static_cast<double>(s.local(k)) * dt;
      const bool got = s.vehicle.tick_command().has_value();
      if (got) {
        s.cmd = *s.vehicle.tick_command();
        s.in_a_row = 0;
        ++s.commands;
        s.fallbacks += s.cmd.fallback ? 1 : 0;
        s.count_give_way();
        s.rec.cycle(s.cmd.cycle_us);
      } else {
        ++s.step_timeouts;
        log(who(s) + ", tick " + std::to_string(s.local(k)) + ": no command within " + std::to_string(o_.step_timeout_s) +
            " s; flying the previous one (" + std::to_string(s.in_a_row + 1) + " in a row)");
        if (++s.in_a_row >= 3) {
          early_end_ = "the executive of " + who(s) + " is not responding";
          break;
        }
      }
      s.vehicle.expect_tick(-1);
      // A new replan request: simulated time stands still until the planner's answer is in.
      if (got && s.cmd.replan_request_id > s.replans) {
        for (std::uint32_t id = s.replans + 1; id <= s.cmd.replan_request_id; ++id) {
          ++plan_waits_;
          const auto w0 = Clock::now();
          const bool answered = wait_until(w0 + seconds(o_.plan_timeout_s), [&] { return s.ground.answered(id); });
          if (answered) wait_until(Clock::now() + std::chrono::seconds(2), [&] { return s.ground.request(id) != nullptr; });
          plan_wait_ms_ += us_since(w0) / 1000.0;
          if (!answered) {
            if (stopped()) {
              interrupted_ = true;
            } else {
              early_end_ = "planner not responding (no answer to " + who(s) + "'s replan request " + std::to_string(id) + " within " +
                           std::to_string(static_cast<long>(o_.plan_timeout_s)) + " s)";
            }
            break;
          }
          s.rec.replan(s.ground.replan_event(id, tau, scenario_.map));
        }
        s.replans = s.cmd.replan_request_id;
        if (interrupted_ || !early_end_.empty()) break;
      }
      s.end_mode = s.cmd.mode;
      if (s.rec.decided(tau, s.cmd.mode, s.cmd.subpath)) land(s, t);
    }
    if (interrupted_ || !early_end_.empty()) break;
    for (auto& s : slots_) {
      if (s->airborne) fly(*s, s->local(k), t, dt, false);
    }
    truth(t, dt);
  }
}

void FleetMission::run_realtime(long end_tick, double dt) {
  const auto period_ns = static_cast<std::int64_t>(std::llround(dt / o_.speed * 1e9));
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  rt::PeriodicDeadline pacer(period_ns, rt::OverrunPolicy::catch_up);
  pacer.start(rt::monotonic_ns());
  const Clock::duration deadline = seconds(o_.command_deadline_s / o_.speed);
  const std::int64_t slice_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(kStopSlice).count();
  for (auto& s : slots_) s->last_new_command = Clock::now();
  for (long k = 0;; ++k) {
    while (!stopped() && pacer.next_deadline_ns() - rt::monotonic_ns() > slice_ns) rt::sleep_until_ns(rt::monotonic_ns() + slice_ns);
    const rt::Release r = pacer.wait();
    if (k > 0) jitter_.push_back(static_cast<double>(std::llabs(r.jitter_ns())) / 1000.0);
    if (stopped()) {
      interrupted_ = true;
      break;
    }
    take();
    if (k > 0) {
      // The period [t_prev, t_prev + dt] is flown by every airborne vehicle with its newest command.
      const long kp = k - 1;
      const double t_prev = static_cast<double>(kp) * dt;
      for (auto& sp : slots_) {
        Slot& s = *sp;
        s.moved = false;
        if (!s.airborne) continue;
        const double tau = static_cast<double>(s.local(kp)) * dt;
        if (const auto& newest = s.vehicle.newest_command(); newest && newest->seq != s.flown_seq) {
          s.cmd = *newest;
          s.flown_seq = s.cmd.seq;
          ++s.commands;
          s.fallbacks += s.cmd.fallback ? 1 : 0;
          s.count_give_way();
          s.rec.cycle(s.cmd.cycle_us);
          s.last_new_command = Clock::now();
          for (std::uint32_t id = s.replans + 1; id <= s.cmd.replan_request_id; ++id) s.requested_at[id] = tau;
          s.replans = std::max(s.replans, s.cmd.replan_request_id);
          s.failsafe = false;  // commands are back
        } else if (Clock::now() - s.last_new_command > seconds(o_.step_timeout_s)) {
          early_end_ = "the executive of " + who(s) + " is not responding";
          break;
        } else if (!s.failsafe && s.flown_seq != 0 && Clock::now() - s.last_new_command > deadline) {
          s.failsafe = true;  // the command is lost: brake to a hold until commands return
          ++failsafe_events_;
          failsafe_engage_ms_.push_back(us_since(s.last_new_command) / 1000.0);
        }
        failsafe_ticks_ += s.failsafe ? 1 : 0;
        while (s.recorded < s.replans && s.ground.answered(s.recorded + 1)) {
          ++s.recorded;
          s.rec.replan(s.ground.replan_event(s.recorded, s.requested_at[s.recorded], scenario_.map));
        }
        s.end_mode = s.cmd.mode;
        if (!s.failsafe && s.rec.decided(tau, s.cmd.mode, s.cmd.subpath)) {
          land(s, t_prev);
          continue;
        }
        fly(s, s.local(kp), t_prev, dt, s.failsafe);
      }
      if (!early_end_.empty()) break;
      truth(t_prev, dt);
      if (k >= end_tick) break;
    }
    const double t = static_cast<double>(k) * dt;
    bool any = false;
    for (auto& s : slots_) {
      if (!s->launched && k >= s->launch_tick) s->launched = s->airborne = true;
      any = any || s->airborne || !s->launched;
    }
    if (!any) break;
    sense(t);
    publish_states(k, dt);
    publish_clocks(k, dt);
    ++ticks_;
    const std::int64_t done = rt::monotonic_ns();
    work_.push_back(static_cast<double>(done - r.wake_ns) / 1000.0);
    pacer.finish(done);
  }
  overruns_ = static_cast<long>(pacer.overruns());
  for (auto& s : slots_) {
    while (s->recorded < s->replans) {
      ++s->recorded;
      s->rec.replan(s->ground.replan_event(s->recorded, s->requested_at[s->recorded], scenario_.map));
    }
  }
}

FleetOutcome FleetMission::run() {
  const auto wall0 = Clock::now();
  FleetOutcome out = startup();
  if (out.exit_code != 0 || !out.error.empty()) {
    if (out.exit_code == 0) out.exit_code = 1;
    return out;
  }
  const double dt = slots_.front()->rec.period_s();
  long end_tick = 0;
  for (auto& s : slots_) {
    const VehicleState init = s->rec.take_off_state();
    s->vehicle.take_off(init);
    s->max_ticks = s->rec.max_ticks(o_.max_time_s);
    s->launch_tick = static_cast<long>(std::ceil(s->launch_s / dt - 1e-9));
    s->rec.start(init, s->max_ticks);
    end_tick = std::max(end_tick, s->launch_tick + s->max_ticks);
  }
  const std::size_t n = slots_.size();
  pairs_.assign(n * n, {});
  met_.assign(n * n, false);
  fr_.separation_m = scenario_.separation_m;
  if (o_.mode == ClockMode::lockstep) {
    run_lockstep(end_tick, dt);
  } else {
    run_realtime(end_tick, dt);
  }
  const std::string early_end = interrupted_ ? "interrupted" : early_end_;
  for (auto& s : slots_) {
    if (!early_end.empty() && s->airborne) s->rec.end(early_end);
  }
  // A flight that ended early (interrupted, a service not answering) lasted as long as the
  // vehicles still in the sky flew, not until the last landing.
  if (!early_end.empty()) mission_end_ = std::max(mission_end_, flown_until_);
  // The end: the threats are gone with the mission, every vehicle has landed, the clocks say so.
  sensors_.dispose_all();
  for (auto& s : slots_) {
    if (s->airborne) s->vehicle.land();
    s->clock.finished({0, sensors_.generation(), s->ground.newest_plan()});
  }
  sensors_.wait_for_acks(DDS_SECS(5));
  for (auto& s : slots_) s->clock.wait_for_acks(DDS_SECS(1));
  take();

  DdsStats& d = out.dds;
  d.mode = o_.mode;
  d.speed = o_.mode == ClockMode::realtime ? o_.speed : 0.0;
  d.mission_id = o_.mission_id;
  d.vehicle_id = static_cast<std::uint32_t>(slots_.front()->id);
  d.domain = o_.domain;
  d.ticks = ticks_;
  d.latency_us = percentiles(std::move(latency_));
  d.plan_waits = plan_waits_;
  d.resends = resends_;
  d.plan_wait_ms = plan_wait_ms_;
  d.threat_reports = sensors_.reports();
  d.jitter_us = percentiles(std::move(jitter_));
  d.work_us = percentiles(std::move(work_));
  d.overruns = overruns_;
  d.failsafe_events = failsafe_events_;
  d.failsafe_ticks = failsafe_ticks_;
  d.failsafe_engage_ms = failsafe_engage_ms_;
  d.failsafe_brake_s = failsafe_brake_s_;
  d.rexmit_bytes_state = d.rexmit_bytes_clock = 0;
  d.have_status = true;
  for (std::size_t i = 0; i < n; ++i) {
    Slot& s = *slots_[i];
    const ExecutiveReport& e = s.ground.executive();
    d.commands += s.commands;
    d.ignored_commands += s.vehicle.ignored_commands();
    d.duplicate_commands += s.vehicle.duplicate_commands();
    d.step_timeouts += s.step_timeouts;
    d.rexmit_bytes_state += std::max(0LL, s.vehicle.state_rexmit_bytes());
    d.rexmit_bytes_clock += std::max(0LL, s.clock.rexmit_bytes());
    d.have_status = d.have_status && e.have_status;
    d.exec_sync_timeouts += e.sync_timeouts;
    d.exec_stale_ticks += e.stale_ticks;
    d.exec_rejected_states += e.rejected_states;
    d.exec_rejected_threats += e.rejected_threats;
    d.exec_rejected_paths += e.rejected_paths;
    d.exec_realtime_sched = d.exec_realtime_sched || e.realtime_sched;
    d.forged_statuses += e.forged;

    flight::FlightEnd end;
    end.end_mode = s.end_mode;
    end.replans = static_cast<int>(s.replans);
    end.idwa.cycles = static_cast<std::uint64_t>(s.commands);
    end.idwa.fallbacks = static_cast<std::uint64_t>(s.fallbacks);
    end.exec.stale_ticks = e.stale_ticks;
    end.exec.rejected_paths = e.rejected_paths;
    end.exec.rejected_threats = e.rejected_threats;
    end.exec.replans_requested = s.replans;
    end.vehicle_clamps = s.vehicle.clamped_commands();
    end.wall_start = wall0;
    flight::FleetVehicleResult& v = fr_.vehicles[i];
    v.id = s.id;
    v.launch_s = s.launch_s;
    v.seed = s.seed;
    v.give_ways = s.give_ways;
    v.flight = s.rec.finish(end);
  }
  for (std::size_t i = 0; i < n * n; ++i) {
    if (met_[i]) fr_.closest.push_back(pairs_[i]);
  }
  std::sort(fr_.closest.begin(), fr_.closest.end(),
            [](const flight::ClosestApproach& x, const flight::ClosestApproach& y) { return x.distance_m < y.distance_m; });
  fr_.mission_time_s = mission_end_;
  fr_.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - wall0).count();
  out.result = fr_;
  out.error = early_end;
  out.exit_code = fr_.all_reached() && fr_.violations() == 0 && fr_.separation_violations == 0 && early_end.empty() ? 0 : 1;
  return out;
}

}  // namespace

FleetOutcome run_fleet_mission(const SimOptions& options, const Scenario& scenario, const std::string& yaml,
                               const executive::ExecutiveConfig& config, const Log& log, const std::atomic<bool>* stop) {
  SimOptions o = options;
  if (o.mission_id == 0) o.mission_id = derive_mission_id();
  FleetMission m(o, scenario, yaml, config, log, stop);
  return m.run();
}

}  // namespace hexnav::hil
