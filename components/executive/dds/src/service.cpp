// ExecutiveService: the endpoints, the three threads and the tick body that wires the units
// (input stage, pacers, outbox, supervisor, run statistics; service.hpp).
#include "hexnav/executive/adapter/service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <stdexcept>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/security.hpp"
#include "hexnav/log/log.hpp"
#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/adapter/input_stage.hpp"
#include "hexnav/executive/adapter/loop_events.hpp"
#include "hexnav/executive/adapter/mission.hpp"
#include "hexnav/executive/adapter/outbox.hpp"
#include "hexnav/rt/realtime.hpp"
#include "hexnav/executive/adapter/supervisor.hpp"
#include "hexnav/executive/executive_run.hpp"
#include "service_endpoints.hpp"

namespace hexnav::executive::adapter {

namespace dds = hexnav::dds;
using rt::monotonic_ns;
using rt::PrivilegeResult;

// The lockstep sync's inputs: the input stage over the readers, waiting on their conditions.
class ExecutiveService::Sync final : public SyncSource {
 public:
  explicit Sync(ExecutiveService& s) : s_(s) {}
  SeenInputs seen() const noexcept override { return s_.input_->seen(); }
  void poll() noexcept override { s_.poll_inputs(); }
  bool wait(std::int64_t max_ns) noexcept override {
    s_.dds_->sync_ws.wait(max_ns);
    return !s_.stopping();
  }
  std::int64_t now_ns() const noexcept override { return monotonic_ns(); }

 private:
  ExecutiveService& s_;
};

namespace {

// Tokens of the waitsets' conditions.
constexpr dds_attach_t kTokenClock = 1;
constexpr dds_attach_t kTokenInput = 2;
constexpr dds_attach_t kTokenStop = 3;

std::shared_ptr<spdlog::logger> service_logger() { return hexnav::log::logger("hexnav-executive"); }

ClockTick to_clock_tick(const hexnav_msg_SimClock& m) noexcept {
  ClockTick c;
  c.vehicle_id = m.vehicle_id;
  c.state = m.state == hexnav_msg_SIM_RUNNING    ? ClockTick::State::running
            : m.state == hexnav_msg_SIM_FINISHED ? ClockTick::State::finished
                                                 : ClockTick::State::other;
  c.mission_id = m.mission_id;
  c.tick = m.tick;
  c.stamp_ns = m.stamp_ns;
  c.period_ns = m.period_ns;
  c.state_seq = m.state_seq;
  c.threat_generation = m.threat_generation;
  c.plan_id = m.plan_id;
  const std::uint32_t n = std::min<std::uint32_t>(m.sky._length, static_cast<std::uint32_t>(kMaxSky));
  for (std::uint32_t i = 0; i < n && m.sky._buffer != nullptr; ++i) {
    const hexnav_msg_SkyVehicle& v = m.sky._buffer[i];
    c.sky[i] = {v.vehicle_id, v.state_seq, v.stamp_ns, v.x_m, v.y_m, v.heading_rad, v.v_mps, v.omega_radps};
  }
  c.sky_count = m.sky._buffer != nullptr ? static_cast<int>(n) : 0;
  return c;
}

}  // namespace

ExecutiveService::ExecutiveService(const ServiceOptions& options)
    : opts_(options),
      stats_(options.window_ticks),
      realtime_(options.speed) {
  // A constructor cannot return a Result, and the service is the RAII owner of its DDS entities:
  // options that do not validate (main checks them first and exits 2) are a caller's bug here.
  if (const Result<void> ok = opts_.validate(); !ok.ok())
    throw std::invalid_argument("executive service options: " + ok.error().to_string());
  const bool offer_deadline = opts_.deadline_qos && opts_.loop == LoopKind::realtime;
  dds_ = std::make_unique<Endpoints>(opts_.domain,
                                     offer_deadline ? dds::profile::command_deadline(opts_.command_deadline_s, opts_.speed) : DDS_INFINITY,
                                     opts_.loop == LoopKind::lockstep, opts_.vehicle_id);
  if (opts_.ros2_names) dds_->ros2_status.enable(dds_->participant, dds::profile::executive_status());
  channel_ = std::make_unique<MissionChannel>();
  events_ = std::make_unique<EventRing>();
  supervisor_ = std::make_unique<Supervisor>(opts_.vehicle_id, *channel_, *events_, opts_.log ? service_logger() : nullptr);
  run_ = std::make_unique<ExecutiveRun>(kMaxThreats);
  input_ = std::make_unique<InputStage>(opts_.vehicle_id, opts_.loop == LoopKind::realtime, opts_.path_cells_capacity, *channel_, *events_,
                                        *run_);
  input_->set_command_seq_window(opts_.command_seq_window);
  input_->set_threat_limits(opts_.threat_limits);
  input_->check_writers(dds::credentials_in_use().has_value());
  outbox_ = std::make_unique<Outbox>();
  status_period_ns_ = std::max<std::int64_t>(1, to_ns(1.0 / opts_.status_hz));

  dds_->loop_ws.attach(dds_->clock_unread, kTokenClock);
  // Lockstep takes states at the ticks only (the sync polls for them): a fleet's every state
  // waking the loop between ticks would be N wake-ups a tick for nothing.
  if (opts_.loop != LoopKind::lockstep) dds_->loop_ws.attach(dds_->state.data_condition(), kTokenInput);
  if (opts_.loop != LoopKind::lockstep && dds_->own_state) dds_->loop_ws.attach(dds_->own_state->data_condition(), kTokenInput);
  dds_->loop_ws.attach(dds_->path.data_condition(), kTokenInput);
  dds_->loop_ws.attach(dds_->threat.data_condition(), kTokenInput);
  dds_->loop_ws.attach(dds_->flight_command.data_condition(), kTokenInput);
  dds_->loop_ws.attach(dds_->stop_guard.handle(), kTokenStop);
  dds_->loop_ws.attach(dds_->mission_posted.handle(), kTokenInput);
  dds_->sync_ws.attach(dds_->state.data_condition(), kTokenInput);
  if (dds_->own_state) dds_->sync_ws.attach(dds_->own_state->data_condition(), kTokenInput);
  dds_->sync_ws.attach(dds_->path.data_condition(), kTokenInput);
  dds_->sync_ws.attach(dds_->threat.data_condition(), kTokenInput);
  dds_->sync_ws.attach(dds_->stop_guard.handle(), kTokenStop);
  dds_->supervisor_ws.attach(dds_->mission.data_condition(), kTokenInput);
  dds_->supervisor_ws.attach(dds_->stop_guard.handle(), kTokenStop);
  publish_telemetry();
}

ExecutiveService::~ExecutiveService() {
  stop();
  join();
  // The input stage (and its current mission) before the channel its mailboxes live in, and
  // before the run its Executive was lent the table of.
  input_.reset();
  run_.reset();
  supervisor_.reset();
}

// ---- threads ----------------------------------------------------------------------------------

void ExecutiveService::start() {
  if (loop_thread_.joinable()) return;
  const PrivilegeResult lock = rt::request_memory_lock(opts_.lock_memory);
  memory_locked_ = lock.granted;
  mlock_detail_ = lock.detail;
  supervisor_thread_ = std::thread([this] { run_supervisor_thread(); });
  publisher_thread_ = std::thread([this] { run_publisher_thread(); });
  // Shared: the loop thread may still be inside set_value() when start() returns.
  auto scheduled = std::make_shared<std::promise<void>>();
  std::future<void> ready = scheduled->get_future();
  loop_thread_ = std::thread([this, scheduled] {
    const PrivilegeResult fifo = rt::request_fifo(opts_.rt_priority);
    realtime_sched_ = fifo.granted;
    sched_detail_ = fifo.detail;
    if (memory_locked_) rt::prefault_stack(128 * 1024);
    if (opts_.on_loop_thread) opts_.on_loop_thread();
    scheduled->set_value();
    run_loop_thread();
  });
  ready.wait();
}

void ExecutiveService::stop() noexcept {
  stop_.store(true, std::memory_order_release);
  if (outbox_) outbox_->wake();
  if (dds_) dds_->stop_guard.trigger();
}

void ExecutiveService::join() {
  if (loop_thread_.joinable()) loop_thread_.join();
  if (publisher_thread_.joinable()) publisher_thread_.join();
  if (supervisor_thread_.joinable()) supervisor_thread_.join();
  publish_outbox();  // what the loop handed over last (its final status)
}

void ExecutiveService::run(const std::function<bool()>& interrupted) {
  start();
  const std::int64_t t0 = monotonic_ns();
  const std::int64_t limit = opts_.exit_after_s > 0 ? to_ns(opts_.exit_after_s) : 0;
  while (!stopping()) {
    if (interrupted ? interrupted() : (std::this_thread::sleep_for(std::chrono::milliseconds(100)), false)) break;
    if (limit > 0 && monotonic_ns() - t0 >= limit) break;
  }
  stop();
  join();
  if (!opts_.stats_json.empty()) {
    std::ofstream f(opts_.stats_json);
    f << stats_json();
    if (!f) service_logger()->error("could not write {}", opts_.stats_json);
  }
}

void ExecutiveService::run_loop_thread() {
  if (opts_.loop == LoopKind::lockstep) {
    run_lockstep();
  } else {
    run_realtime();
  }
}

void ExecutiveService::run_realtime() noexcept {
  realtime_.start(monotonic_ns(), input_->period_ns());
  while (!stopping()) {
    const RealtimePacer::Tick t = realtime_.wait();
    stats_.record_jitter(t.jitter_ns());
    tick(t.k, t.now_s, to_ns(t.now_s));
    const RealtimePacer::Finish f = realtime_.finish(monotonic_ns(), input_->period_ns());
    if (f.overrun) stats_.record_overrun(f.skipped);
  }
  publish_status(true);
  publish_telemetry();
}

void ExecutiveService::run_lockstep() noexcept {
  Sync sync(*this);
  dds_attach_t tokens[8];
  const std::int64_t sync_timeout_ns = to_ns(opts_.sync_timeout_s);
  while (!stopping()) {
    const std::int64_t until_status = next_status_ns_ - monotonic_ns();
    dds_->loop_ws.wait(std::clamp<std::int64_t>(until_status, DDS_MSECS(1), DDS_MSECS(100)), tokens, 8);
    if (stopping()) break;
    if (dds_->mission_posted.triggered()) dds_->mission_posted.clear();  // taken by the poll below
    poll_inputs();
    dds_sample_info_t info;
    while (!stopping() && dds_->read_clock(info) > 0) {
      if (!info.valid_data) continue;
      const ClockTick c = to_clock_tick(*dds_->clock_sample);
      if (c.vehicle_id != opts_.vehicle_id) continue;
      const std::int64_t period_ns = input_->period_ns();
      const double clock_t_s = mission_time_s(c.stamp_ns, period_ns, input_->period_s());
      const LockstepPacer::Decision d = lockstep_.on_clock(c, period_ns);
      if (d.repeat) {
        // The simulator asks again: the answer was lost or is late. The same sample again
        // (same seq and tick: the simulator keeps the first it gets), twice: after a lost
        // sample a best-effort reader was seen to get the next one only with the one after it
        // (docs/dds.md#reliability-under-packet-loss).
        if (answered_tick_) {
          for (int copy = 0; copy < 2; ++copy) {
            if (dds_->command.write(dds_->command_sample) == DDS_RETCODE_OK) ++resent_commands_;
          }
        }
        continue;
      }
      LoopEvent e;
      e.tick = c.tick;
      if (d.finished) {
        e.kind = LoopEvent::Kind::sim_finished;
        e.a = c.mission_id;
        e.t_s = clock_t_s;
        events_->emit(e);
      }
      if (!d.step) continue;
      if (d.period_mismatch) {
        e.kind = LoopEvent::Kind::period_mismatch;
        e.t_s = 0.0;
        e.a = static_cast<std::uint64_t>(c.period_ns);
        e.b = static_cast<std::uint64_t>(period_ns);
        events_->emit(e);
      }
      const LockstepPacer::Sync synced = LockstepPacer::sync(c, sync, sync_timeout_ns);
      if (synced == LockstepPacer::Sync::stopped || stopping()) break;
      if (synced == LockstepPacer::Sync::timed_out) {
        ++sync_timeouts_;
        LoopEvent t;
        t.kind = LoopEvent::Kind::sync_timeout;
        t.tick = c.tick;
        t.t_s = mission_time_s(c.stamp_ns, input_->period_ns(), input_->period_s());
        describe_missing(c, input_->seen(), t.text);
        events_->emit(t);
      }
      const std::int64_t t0 = monotonic_ns();
      input_->set_sky(c);
      const std::uint64_t commands_before = commands_;
      tick(c.tick, mission_time_s(c.stamp_ns, input_->period_ns(), input_->period_s()), c.stamp_ns);
      answered_tick_ = commands_ > commands_before;
      // No deadline in lockstep; a tick that took longer than a control period of wall time
      // would not have kept up in real time.
      if (monotonic_ns() - t0 > input_->period_ns()) stats_.record_overrun(0);
      lockstep_.stepped(c);
    }
    publish_status(false);
    publish_telemetry();
  }
  publish_status(true);
  publish_telemetry();
}

void ExecutiveService::run_publisher_thread() {
  std::uint32_t seen = outbox_->mark();
  while (!stopping()) {
    seen = outbox_->wait(seen);
    publish_outbox();
  }
}

int ExecutiveService::publish_outbox() {
  return outbox_->publish(
      [this](const hexnav_msg_ExecutiveStatus& s) {
        const bool ok = dds_->status.write(s) == DDS_RETCODE_OK;
        // The ROS 2 copy is a courtesy to ROS 2 tools: its failure does not hold the status back.
        dds_->ros2_status.write(s);
        return ok;
      },
                          [this](const hexnav_msg_ReplanRequest& r) { return dds_->replan.write(r) == DDS_RETCODE_OK; });
}

void ExecutiveService::run_supervisor_thread() {
  const auto once = [this] {
    bool posted = false;
    dds_->mission.take_each([this, &posted](const hexnav_msg_MissionRequest& m, const dds_sample_info_t& info) {
      posted = supervisor_->offer(m, info.valid_data) || posted;
    });
    if (posted) dds_->mission_posted.trigger();
    supervisor_->collect();
    supervisor_->log(telemetry_.load(), monotonic_ns());
  };
  while (!stopping()) {
    dds_->supervisor_ws.wait(DDS_MSECS(100));
    if (stopping()) break;
    once();
  }
  supervisor_->collect();
  supervisor_->log(telemetry_.load(), monotonic_ns());
}

// ---- the tick body (loop thread) ------------------------------------------------------------------

void ExecutiveService::poll_inputs() noexcept { input_->poll(dds_->inputs); }

void ExecutiveService::tick(std::uint64_t tick, double now_s, std::int64_t stamp_ns) noexcept {
  const std::int64_t t0 = monotonic_ns();
  now_s_ = now_s;
  input_->set_time(tick, now_s);
  poll_inputs();
  ++ticks_;
  if (Executive* ex = run_->executive()) step_mission(*ex, tick, now_s, stamp_ns, t0);
  publish_status(false);
  stats_.record_work(monotonic_ns() - t0);
  publish_telemetry();
}

void ExecutiveService::step_mission(Executive& ex, std::uint64_t tick, double now_s, std::int64_t stamp_ns, std::int64_t t0) noexcept {
  if (input_->mission_serial() != stepped_serial_) {  // a new mission: its modes start at idle
    stepped_serial_ = input_->mission_serial();
    last_mode_ = Mode::idle;
    last_reason_ = Reason::none;
  }
  ExecutiveInputs in;
  in.now_s = now_s;
  in.has_state = input_->has_state();
  in.state = input_->state();
  in.state_stamp_s = input_->state_stamp_s();
  in.others = input_->others(now_s);  // the fleet's other vehicles (none for a lone one)
  in.threats_unknown = input_->threats_unknown();  // a threat the full table could not take: hold
  const ExecutiveOutput& out = ex.step(in);
  const bool blind = !in.has_state || out.reason == Reason::state_stale || out.reason == Reason::state_invalid;
  CommandContext cc;
  cc.vehicle_id = opts_.vehicle_id;
  cc.stamp_ns = stamp_ns;
  cc.seq = ++command_seq_;
  cc.state_seq = blind ? 0 : input_->state_seq();
  cc.tick = tick;
  cc.plan_id = input_->flown_plan_id();
  cc.replan_request_id = ex.replan_request().id;
  cc.cycle_us = static_cast<float>(static_cast<double>(monotonic_ns() - t0) / 1e3);
  fill_command(dds_->command_sample, out, cc);
  if (dds_->command.write(dds_->command_sample) == DDS_RETCODE_OK) {
    ++commands_;
  } else {
    ++write_errors_;
  }
  if (out.replan_requested) {
    // Posted to the publisher thread: Cyclone allocates a serialised sample for every write
    // larger than its 256-byte pool entries, and a ReplanRequest with pop-ups is.
    hexnav_msg_ReplanRequest& rq = outbox_->replan();
    fill_replan_request(rq, opts_.vehicle_id, input_->mission_id(), ex.replan_request(), ex.known_popups(), ex.config().idwa.safety_radius_m);
    const std::uint32_t avoided = rq.avoid._length;
    outbox_->post_replan();
    LoopEvent e;
    e.kind = LoopEvent::Kind::replan_requested;
    e.tick = tick;
    e.t_s = now_s;
    e.a = ex.replan_request().id;
    e.b = avoided;
    e.reason = ex.replan_request().reason;
    events_->emit(e);
  }
  if (out.mode != last_mode_ || out.reason != last_reason_) {
    LoopEvent e;
    e.kind = LoopEvent::Kind::mode_changed;
    e.tick = tick;
    e.t_s = now_s;
    e.from_mode = last_mode_;
    e.from_reason = last_reason_;
    e.mode = out.mode;
    e.reason = out.reason;
    e.text.add(out.transition);  // the state machine's transition (docs/executive.md#the-transition-table)
    events_->emit(e);
    last_mode_ = out.mode;
    last_reason_ = out.reason;
  }
}

void ExecutiveService::publish_status(bool force) noexcept {
  const std::int64_t wall = monotonic_ns();
  const Executive* ex = run_->executive();
  const std::uint64_t mission = input_->mission_id();
  const Mode mode = ex != nullptr ? ex->last().mode : Mode::idle;
  const Reason reason = ex != nullptr ? ex->last().reason : Reason::none;
  const std::uint32_t plan = input_->flown_plan_id();
  const std::uint64_t ack = input_->ack().seq;
  const bool changed = mission != published_mission_ || plan != published_plan_ || mode != published_mode_ || reason != published_reason_ ||
                       ack != published_ack_;
  if (!force && !changed && wall < next_status_ns_) return;
  next_status_ns_ = wall + status_period_ns_;
  StatusContext ctx;
  ctx.vehicle_id = opts_.vehicle_id;
  ctx.stamp_ns = to_ns(now_s_);
  ctx.mission_id = mission;
  ctx.exec = ex;
  ctx.loop = opts_.loop == LoopKind::lockstep ? hexnav_msg_LOOP_LOCKSTEP : hexnav_msg_LOOP_REALTIME;
  ctx.realtime_sched = realtime_sched_;
  ctx.memory_locked = memory_locked_;
  ctx.plan_id = plan;
  ctx.period_s = static_cast<float>(input_->period_s());
  const CycleSummary cyc = stats_.cycle();
  ctx.window_ticks = cyc.window_ticks;
  ctx.cycle.cycles = cyc.cycles;
  ctx.cycle.overruns = cyc.overruns;
  ctx.cycle.last_us = cyc.last_us;
  ctx.cycle.p50_us = cyc.p50_us;
  ctx.cycle.p99_us = cyc.p99_us;
  ctx.cycle.max_us = cyc.max_us;
  ctx.cycle.jitter_p99_us = cyc.jitter_p99_us;
  ctx.cycle.jitter_max_us = cyc.jitter_max_us;
  ctx.counters = counters();
  dds_liveliness_changed_status_t live{};
  ctx.planner_alive = dds_get_liveliness_changed_status(dds_->planner.handle(), &live) == DDS_RETCODE_OK && live.alive_count > 0;
  ctx.last_error = input_->last_error().c_str();
  ctx.ack = &input_->ack();
  fill_status(outbox_->status(), ctx);
  outbox_->post_status();
  published_mission_ = mission;
  published_plan_ = plan;
  published_mode_ = mode;
  published_reason_ = reason;
  published_ack_ = ack;
}

ServiceCounters ExecutiveService::counters() const noexcept {
  ServiceCounters c = input_->counters();
  c.sync_timeouts = sync_timeouts_;
  return c;
}

void ExecutiveService::publish_telemetry() noexcept {
  Telemetry t;
  const Executive* ex = run_->executive();
  t.ticks = ticks_;
  t.commands = commands_;
  t.resent_commands = resent_commands_;
  t.statuses = outbox_->statuses_posted();
  t.mission_id = input_->mission_id();
  t.plan_id = input_->flown_plan_id();
  t.mode = ex != nullptr ? ex->last().mode : Mode::idle;
  t.reason = ex != nullptr ? ex->last().reason : Reason::none;
  t.now_s = now_s_;
  t.period_s = input_->period_s();
  t.known_threats = run_->threats().size();
  t.counters = counters();
  t.taken = input_->taken();
  t.overruns = stats_.overruns();
  t.skipped_releases = stats_.skipped_releases();
  t.events_dropped = events_->dropped();
  t.write_errors = write_errors_ + outbox_->write_errors();
  t.last_error = input_->last_error();
  t.last_state_error = input_->last_state_error();
  t.last_path_error = input_->last_path_error();
  t.last_threat_error = input_->last_threat_error();
  telemetry_.store(t);
}

// ---- statistics (after join) ------------------------------------------------------------------------

RunStats ExecutiveService::run_stats() const noexcept { return stats_.totals(realtime_sched_, memory_locked_, counters()); }

RunReport ExecutiveService::report() const noexcept {
  RunReport r;
  r.stats = run_stats();
  r.loop = opts_.loop;
  r.fifo_requested = opts_.rt_priority > 0;
  r.mlock_requested = opts_.lock_memory;
  r.speed = opts_.speed;
  r.period_s = input_->period_s();
  r.vehicle_id = opts_.vehicle_id;
  return r;
}

std::string ExecutiveService::stats_text() const { return adapter::stats_text(report()); }
std::string ExecutiveService::stats_json() const { return adapter::stats_json(report()); }

}  // namespace hexnav::executive::adapter
