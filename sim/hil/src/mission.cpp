#include "hexnav/hil/mission.hpp"

#include <algorithm>
#include <chrono>
#include <memory>

#include "hexnav/common/path.hpp"
#include "hexnav/dds/config.hpp"

namespace hexnav::hil {

using namespace hexnav::dds;
using Clock = std::chrono::steady_clock;

namespace {
Clock::duration seconds(double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }
}  // namespace

Mission::Mission(const SimOptions& o, const Scenario& s, const executive::ExecutiveConfig& c, const Log& log,
                 const std::atomic<bool>* stop)
    : o_(o),
      scenario_(s),
      config_(c),
      log_(log),
      stop_(stop),
      domain_(o.open_domain ? open_domain(o.domain) : std::nullopt),
      topics_(o.domain),
      ground_(topics_, o),
      vehicle_(topics_, o, true_limits_or_believed(s, c.limits)),
      loop_(0.0, [this](const std::string& line) { this->log(line); }),
      rec_(loop_.add(std::make_unique<flight::LoopVehicle>(s, std::nullopt, c, o.popup_guard_m, flight::FlightOptions{}.hold_settle_s,
                                                           vehicle_.model()))
               .rec),
      sensors_(topics_, o.source_id),
      clock_(topics_, o, c.idwa.control_period_s),
      ws_(topics_.participant),
      progress_(o.progress) {
  ground_.attach(ws_);
  vehicle_.attach(ws_);
}

void Mission::take() {
  ground_.take();
  vehicle_.take();
}

void Mission::wait_data(std::chrono::nanoseconds max) { ws_.wait(max.count()); }

void Mission::publish_tick(long k, double t) {
  sensors_.sense(rec_, t, vehicle_.state().position_m);
  const std::uint64_t seq = vehicle_.publish_state(t);
  take();  // the latest plan_id seen goes into the clock
  clock_.running(k, t, {seq, sensors_.generation(), ground_.newest_plan()});
  if (progress_.due()) show_progress(t);
}

void Mission::resend_tick() {
  for (int copy = 0; copy < 2; ++copy) {  // twice: the second brings the first past a loss (clock.hpp)
    vehicle_.resend_state();
    clock_.resend();
  }
}

void Mission::show_progress(double t) {
  const double left = remaining_along(rec_.key_node_points(), vehicle_.state().position_m);
  const double wall = std::chrono::duration<double>(Clock::now() - flying_since_).count();
  progress_.update(progress_text(t, left, route_m_, wall));
}

SimOutcome Mission::startup() {
  SimOutcome out;
  log("mission " + std::to_string(o_.mission_id) + " (" + scenario_.name + ", seed " + std::to_string(o_.seed) + ", " +
      to_string(o_.algo) + ") for vehicle " + std::to_string(o_.vehicle_id) + " on DDS domain " + std::to_string(o_.domain) + " (" +
      config_description() + ")");
  ground_.send_mission(scenario_);
  log("waiting for the initial plan (up to " + std::to_string(static_cast<long>(o_.start_timeout_s)) + " s)");
  // Written again every second until answered (clock.hpp wait_for_repeating).
  const auto resend = [&] {
    if (++resent_requests_ == 1) log("no answer yet: writing the mission request again every second");
    ground_.send_mission(scenario_);
  };
  if (!wait_for_repeating(*this, stop_, Clock::now() + seconds(o_.start_timeout_s), [&] { return ground_.answer(1) != nullptr; }, resend)) {
    out.error = stopped() ? "interrupted while waiting for the initial plan"
                          : "no plan for mission " + std::to_string(o_.mission_id) + " within " + std::to_string(static_cast<long>(o_.start_timeout_s)) +
                                " s (is hexnav-mission-planner running on DDS domain " + std::to_string(o_.domain) + "?)";
    return out;
  }
  const PathAnswer& a = *ground_.answer(1);
  if (const PlanProblem p = initial_plan_problem(a, scenario_, o_.mission_id); !p.ok()) {
    out.exit_code = p.exit_code;
    out.error = p.message;
    return out;
  }
  rec_.set_plan(a.cells, a.runtime_ms, a.gap_pct, a.flown, a.flown_why, a.optimum_turns);
  log("plan 1: " + std::to_string(a.cells.size()) + " cells, " + std::to_string(rec_.key_nodes().size()) + " key nodes, planned in " +
      std::to_string(static_cast<long>(a.runtime_ms)) + " ms; waiting for the executive");
  // Readiness includes matched readers, which wake no waitset: looked at every millisecond.
  // The executive may lack the request too: written again every second until it is ready.
  if (!wait_for_repeating(*this, stop_, Clock::now() + seconds(o_.start_timeout_s), [&] { return executive_ready(); }, resend, kStartResend,
                          std::chrono::milliseconds(1))) {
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

void Mission::finish_dds() {
  // The threats are gone with the mission; then the clock says it is over.
  sensors_.dispose_all();
  clock_.finished({0, sensors_.generation(), ground_.newest_plan()});
  // Let reliable readers have them before the writers go with the process.
  sensors_.wait_for_acks(DDS_SECS(5));
  clock_.wait_for_acks(DDS_SECS(1));
}

DdsStats Mission::stats(const ClockRun& run) const {
  DdsStats d;
  d.mode = o_.mode;
  d.speed = o_.mode == ClockMode::realtime ? o_.speed : 0.0;
  d.mission_id = o_.mission_id;
  d.vehicle_id = o_.vehicle_id;
  d.domain = o_.domain;
  add_clock_run(d, run);
  d.ticks = clock_.ticks();
  d.ignored_commands = vehicle_.ignored_commands();
  d.duplicate_commands = vehicle_.duplicate_commands();
  d.withheld_states = vehicle_.withheld_states();
  d.threat_reports = sensors_.reports();
  d.rexmit_bytes_state = vehicle_.state_rexmit_bytes();
  d.rexmit_bytes_clock = clock_.rexmit_bytes();
  const ExecutiveReport& e = ground_.executive();
  d.have_status = e.have_status;
  d.exec_sync_timeouts = e.sync_timeouts;
  d.exec_stale_ticks = e.stale_ticks;
  d.exec_rejected_states = e.rejected_states;
  d.exec_rejected_threats = e.rejected_threats;
  d.exec_rejected_paths = e.rejected_paths;
  d.exec_realtime_sched = e.realtime_sched;
  d.forged_statuses = e.forged;
  return d;
}

SimOutcome Mission::run() {
  const auto wall0 = Clock::now();
  SimOutcome out = startup();
  if (out.exit_code != 0 || !out.error.empty()) {
    if (out.exit_code == 0) out.exit_code = 1;
    out.dds = stats({});
    return out;
  }
  flight::LoopVehicle& v = *loop_.vehicles().front();
  v.seed = o_.seed;
  const VehicleState init = loop_.launch(o_.max_time_s).front();
  route_m_ = remaining_along(rec_.key_node_points(), init.position_m);
  flying_since_ = Clock::now();
  const ClockOptions co = clock_options(o_);
  // The clocks' lines go through log(), which clears the progress line first.
  const Log clock_log = [this](const std::string& line) { log(line); };
  const ClockRun run = o_.mode == ClockMode::lockstep ? run_lockstep(loop_, *this, co, clock_log, stop_) : run_realtime(loop_, *this, co, stop_);
  progress_.clear();
  const std::string early_end = loop_.early_end();
  loop_.close();
  finish_dds();
  take();

  const DdsStats d = stats(run);
  flight::FlightEnd end;
  end.end_mode = run.end_mode;
  end.replans = static_cast<int>(run.replans);
  end.idwa.cycles = static_cast<std::uint64_t>(run.commands);
  end.idwa.fallbacks = static_cast<std::uint64_t>(run.fallbacks);
  end.exec.stale_ticks = d.exec_stale_ticks;
  end.exec.rejected_paths = d.exec_rejected_paths;
  end.exec.rejected_threats = d.exec_rejected_threats;
  end.exec.replans_requested = run.replans;
  end.vehicle_clamps = vehicle_.clamped_commands();
  end.wall_start = wall0;
  out.result = rec_.finish(end);
  out.dds = d;
  out.error = early_end;
  out.exit_code = out.result->reached && out.result->violations == 0 && early_end.empty() ? 0 : 1;
  return out;
}

SimOutcome run_mission(const SimOptions& options, const Scenario& scenario,
                       const executive::ExecutiveConfig& config, const Log& log, const std::atomic<bool>* stop) {
  SimOptions o = options;
  if (o.mission_id == 0) o.mission_id = derive_mission_id();
  Mission m(o, scenario, config, log, stop);
  return m.run();
}

}  // namespace hexnav::hil
