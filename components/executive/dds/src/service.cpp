#include "hexnav/executive/adapter/service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hexnav/dds/mission.hpp"
#include "hexnav/executive/wire/modes.hpp"
#include "hexnav/rt/periodic.hpp"
#include "hexnav/rt/realtime.hpp"

namespace hexnav::executive::adapter {

namespace dds = hexnav::dds;
using rt::monotonic_ns;
using rt::PrivilegeResult;

const char* to_string(LoopKind k) { return k == LoopKind::lockstep ? "lockstep" : "realtime"; }

std::optional<std::string> ServiceOptions::validate() const {
  const auto bad = [](const char* f, const char* rule) { return std::string(f) + ": " + rule; };
  if (domain > 230) return bad("domain", "must be in 0..230 (Cyclone's range of domain ids)");
  if (!std::isfinite(speed) || speed <= 0.0 || speed > 1000.0) return bad("speed", "must be in (0, 1000] simulated s per wall s");
  if (rt_priority < 0 || rt_priority > 99) return bad("rt_priority", "must be in 0..99 (0: do not ask for SCHED_FIFO)");
  if (!std::isfinite(status_hz) || status_hz <= 0.0 || status_hz > 100.0) return bad("status_hz", "must be in (0, 100] Hz");
  if (!std::isfinite(exit_after_s) || exit_after_s < 0.0) return bad("exit_after_s", "must be >= 0 (0: until stopped)");
  if (!std::isfinite(sync_timeout_s) || sync_timeout_s <= 0.0 || sync_timeout_s > 60.0)
    return bad("sync_timeout_s", "must be in (0, 60] s");
  if (window_ticks < 1 || window_ticks > 100000) return bad("window_ticks", "must be in 1..100000");
  if (path_cells_capacity < 1 || path_cells_capacity > (1U << 24)) return bad("path_cells_capacity", "must be in 1..2^24");
  return std::nullopt;
}

// A mission built by the supervisor (allocating) and flown by the loop.
struct Mission {
  std::uint64_t mission_id = 0;
  std::string name;
  ExecutiveConfig config;
  StateLimits limits;
  std::unique_ptr<Executive> exec;
  std::vector<Vec2> key_nodes;  // set_path's buffer, max_key_nodes long
  std::int64_t period_ns = 0;
};

struct ExecutiveService::LoopEvent {
  enum class Kind : std::uint8_t {
    mission_started,   // a: mission id
    path_flown,        // a: plan id, b: key nodes
    path_unavailable,  // a: plan id; text: the planner's reason
    no_plan,           // a: plan id; text: the planner's reason
    replan_requested,  // a: request id, b: pop-ups in avoid; reason
    mode_changed,      // from_mode/from_reason -> mode/reason
    sync_timeout,      // tick; text: what was missing
    sim_finished,      // a: mission id (SimClock state SIM_FINISHED)
    seq_restarted,     // a: the last seq accepted before, b: the seq accepted now
    period_mismatch,   // a: SimClock.period_ns, b: the mission's control period (ns)
  };
  Kind kind = Kind::mission_started;
  std::uint64_t tick = 0;
  double t_s = 0.0;
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  Mode mode = Mode::idle;
  Reason reason = Reason::none;
  Mode from_mode = Mode::idle;
  Reason from_reason = Reason::none;
  FixedText<160> text;
};

struct ExecutiveService::Endpoints {
  explicit Endpoints(dds_domainid_t domain)
      : participant(domain),
        mission_topic(participant, dds::profile::mission_request()),
        mission(participant, mission_topic, dds::profile::mission_request()),
        path_topic(participant, dds::profile::global_path()),
        path(participant, path_topic, dds::profile::global_path()),
        threat_topic(participant, dds::profile::threat_report()),
        threat(participant, threat_topic, dds::profile::threat_report()),
        state_topic(participant, dds::profile::vehicle_state()),
        state(participant, state_topic, dds::profile::vehicle_state()),
        clock_topic(participant, dds::profile::sim_clock()),
        clock(participant, clock_topic, dds::profile::sim_clock()),
        planner_topic(participant, dds::profile::planner_status()),
        planner(participant, planner_topic, dds::profile::planner_status()),
        command_topic(participant, dds::profile::velocity_command()),
        command(participant, command_topic, dds::profile::velocity_command()),
        replan_topic(participant, dds::profile::replan_request()),
        replan(participant, replan_topic, dds::profile::replan_request()),
        status_topic(participant, dds::profile::executive_status()),
        status(participant, status_topic, dds::profile::executive_status()),
        stop_guard(participant),
        loop_ws(participant),
        sync_ws(participant),
        supervisor_ws(participant) {}

  dds::Participant participant;
  dds::Topic<hexnav_msg_MissionRequest> mission_topic;
  dds::Reader<hexnav_msg_MissionRequest> mission;
  dds::Topic<hexnav_msg_GlobalPath> path_topic;
  dds::Reader<hexnav_msg_GlobalPath> path;
  dds::Topic<hexnav_msg_ThreatReport> threat_topic;
  dds::Reader<hexnav_msg_ThreatReport> threat;
  dds::Topic<hexnav_msg_VehicleState> state_topic;
  dds::Reader<hexnav_msg_VehicleState> state;
  dds::Topic<hexnav_msg_SimClock> clock_topic;
  dds::Reader<hexnav_msg_SimClock> clock;
  dds::Topic<hexnav_msg_PlannerStatus> planner_topic;
  dds::Reader<hexnav_msg_PlannerStatus> planner;
  dds::Topic<hexnav_msg_VelocityCommand> command_topic;
  dds::Writer<hexnav_msg_VelocityCommand> command;
  dds::Topic<hexnav_msg_ReplanRequest> replan_topic;
  dds::Writer<hexnav_msg_ReplanRequest> replan;
  dds::Topic<hexnav_msg_ExecutiveStatus> status_topic;
  dds::Writer<hexnav_msg_ExecutiveStatus> status;
  dds::GuardCondition stop_guard;
  dds::WaitSet loop_ws;        // lockstep: clock, inputs, stop
  dds::WaitSet sync_ws;        // lockstep sync: inputs, stop
  dds::WaitSet supervisor_ws;  // missions, stop
  dds::Sample<hexnav_msg_SimClock> clock_sample;
  hexnav_msg_VelocityCommand command_sample{};
};

namespace {

constexpr int kThreatBatch = 128;
constexpr std::int64_t kSecond_ns = 1'000'000'000;
// Tokens of the waitsets' conditions.
constexpr dds_attach_t kTokenClock = 1;
constexpr dds_attach_t kTokenInput = 2;
constexpr dds_attach_t kTokenStop = 3;

void log_line(const std::string& s) { std::fprintf(stderr, "hexnav-executive: %s\n", s.c_str()); }

std::string fmt_t(double t_s) {
  char b[32];
  std::snprintf(b, sizeof b, "t=%.1f s", t_s);
  return b;
}

}  // namespace

ExecutiveService::ExecutiveService(const ServiceOptions& options)
    : opts_(options),
      events_(std::make_unique<SpscRing<LoopEvent, 256>>()),
      work_window_(options.window_ticks),
      jitter_window_(options.window_ticks) {
  if (auto bad = opts_.validate()) throw std::invalid_argument("executive service options: " + *bad);
  dds_ = std::make_unique<Endpoints>(opts_.domain);
  // The path reader's two buffers get room once for the longest path it takes without
  // allocating (docs/dds.md#allocation).
  const auto key_nodes = static_cast<std::uint32_t>(ExecutiveConfig{}.max_key_nodes);
  for (dds::Sample<hexnav_msg_GlobalPath>* s : {&dds_->path.latest_buffer(), &dds_->path.scratch_buffer()}) {
    dds::reserve((*s)->key_nodes_m, key_nodes);
    dds::reserve((*s)->key_node_cells, key_nodes);
    dds::reserve((*s)->cells, opts_.path_cells_capacity);
  }
  threats_ = std::make_unique<ThreatEntry[]>(kMaxThreats);
  threat_batch_ = std::make_unique<ThreatChange[]>(kThreatBatch);
  status_scratch_ = std::make_unique<StatusOut>();
  replan_scratch_ = std::make_unique<ReplanOut>();
  status_period_ns_ = std::max<std::int64_t>(1, to_ns(1.0 / opts_.status_hz));

  dds_->loop_ws.attach(dds_->clock.data_condition(), kTokenClock);
  dds_->loop_ws.attach(dds_->state.data_condition(), kTokenInput);
  dds_->loop_ws.attach(dds_->path.data_condition(), kTokenInput);
  dds_->loop_ws.attach(dds_->threat.data_condition(), kTokenInput);
  dds_->loop_ws.attach(dds_->stop_guard.handle(), kTokenStop);
  dds_->sync_ws.attach(dds_->state.data_condition(), kTokenInput);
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
  delete current_;
}

double ExecutiveService::period_s() const noexcept { return period_s_; }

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
    scheduled->set_value();
    run_loop_thread();
  });
  ready.wait();
}

void ExecutiveService::stop() noexcept {
  stop_.store(true, std::memory_order_release);
  wake_publisher();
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
    if (!f) log_line("could not write " + opts_.stats_json);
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
  const auto wall_period = [this] { return std::max<std::int64_t>(1, std::llround(static_cast<double>(period_ns_) / opts_.speed)); };
  rt::PeriodicDeadline pacer(wall_period());
  const std::int64_t start = monotonic_ns();
  pacer.start(start);
  std::uint64_t k = 0;
  while (!stopping()) {
    const rt::Release r = pacer.wait();
    jitter_hist_.record(r.jitter_ns());
    jitter_window_.add(static_cast<float>(static_cast<double>(r.jitter_ns()) / 1e3));
    // The executive's clock: simulated seconds since the loop started.
    const double now_s = opts_.speed * static_cast<double>(r.wake_ns - start) * 1e-9;
    tick(k++, now_s, to_ns(now_s));
    // A mission with another control period takes effect from the next release.
    if (wall_period() != pacer.period_ns()) pacer.set_period(wall_period());
    // Work past the next release: counted, and the missed releases skipped (not run late).
    pacer.finish(monotonic_ns());
    overruns_ = pacer.overruns();
    skipped_releases_ = pacer.skipped();
  }
  publish_status(true);
  publish_telemetry();
}

void ExecutiveService::run_lockstep() noexcept {
  dds_attach_t tokens[8];
  while (!stopping()) {
    const std::int64_t until_status = next_status_ns_ - monotonic_ns();
    const std::int64_t timeout = std::clamp<std::int64_t>(until_status, DDS_MSECS(1), DDS_MSECS(100));
    dds_->loop_ws.wait(timeout, tokens, 8);
    if (stopping()) break;
    poll_inputs(now_s_);
    dds_sample_info_t info;
    while (!stopping() && dds_->clock.take_one(dds_->clock_sample, info) > 0) {
      if (!info.valid_data) continue;
      const hexnav_msg_SimClock& c = *dds_->clock_sample;
      if (c.vehicle_id != opts_.vehicle_id) continue;
      if (c.state == hexnav_msg_SIM_FINISHED && c.mission_id != finished_mission_) {
        finished_mission_ = c.mission_id;
        LoopEvent e;
        e.kind = LoopEvent::Kind::sim_finished;
        e.a = c.mission_id;
        e.tick = c.tick;
        e.t_s = mission_time_s(c.stamp_ns, period_ns_, period_s_);
        emit(e);
      }
      if (c.state != hexnav_msg_SIM_RUNNING) continue;
      if (have_clock_ && c.mission_id == clock_mission_ && c.tick == clock_tick_) continue;  // seen
      if (c.period_ns != period_ns_ && c.mission_id != period_warned_mission_) {
        // The executive steps on its mission's control period whatever the clock says; a
        // simulator on another period flies a different vehicle than the executive predicts.
        period_warned_mission_ = c.mission_id;
        LoopEvent e;
        e.kind = LoopEvent::Kind::period_mismatch;
        e.tick = c.tick;
        e.a = static_cast<std::uint64_t>(c.period_ns);
        e.b = static_cast<std::uint64_t>(period_ns_);
        emit(e);
      }
      sync_wait(c);
      if (stopping()) break;
      const std::int64_t t0 = monotonic_ns();
      tick(c.tick, mission_time_s(c.stamp_ns, period_ns_, period_s_), c.stamp_ns);
      // No deadline in lockstep; a tick that took longer than a control period of wall time
      // would not have kept up in real time.
      if (monotonic_ns() - t0 > period_ns_) ++overruns_;
      have_clock_ = true;
      clock_mission_ = c.mission_id;
      clock_tick_ = c.tick;
    }
    publish_status(false);
    publish_telemetry();
  }
  publish_status(true);
  publish_telemetry();
}

bool ExecutiveService::synced(const hexnav_msg_SimClock& c) const noexcept {
  if (c.state_seq != 0 && seen_state_seq_ < c.state_seq) return false;
  if (max_generation_ < c.threat_generation) return false;
  if (c.plan_id != 0) {
    if (current_ == nullptr || current_->mission_id != c.mission_id || seen_plan_id_ < c.plan_id) return false;
  }
  return true;
}

void ExecutiveService::sync_wait(const hexnav_msg_SimClock& c) noexcept {
  if (synced(c)) return;
  const std::int64_t deadline = monotonic_ns() + to_ns(opts_.sync_timeout_s);
  for (;;) {
    poll_inputs(now_s_);
    if (synced(c)) return;
    const std::int64_t left = deadline - monotonic_ns();
    if (left <= 0) break;
    dds_->sync_ws.wait(std::min<std::int64_t>(left, DDS_MSECS(10)));
    if (stopping()) return;
  }
  ++counters_.sync_timeouts;
  LoopEvent e;
  e.kind = LoopEvent::Kind::sync_timeout;
  e.tick = c.tick;
  e.t_s = mission_time_s(c.stamp_ns, period_ns_, period_s_);
  if (c.state_seq != 0 && seen_state_seq_ < c.state_seq) {
    e.text.add("vehicle state seq ").add_uint(c.state_seq).add(" (seen ").add_uint(seen_state_seq_).add(") ");
  }
  if (max_generation_ < c.threat_generation) {
    e.text.add("threat generation ").add_uint(c.threat_generation).add(" (seen ").add_uint(max_generation_).add(") ");
  }
  if (c.plan_id != 0 && !(current_ != nullptr && current_->mission_id == c.mission_id && seen_plan_id_ >= c.plan_id)) {
    e.text.add("mission ").add_uint(c.mission_id).add(" plan ").add_uint(c.plan_id);
  }
  emit(e);
}

void ExecutiveService::wake_publisher() noexcept {
  outbox_seq_.fetch_add(1, std::memory_order_release);
  outbox_seq_.notify_one();
}

void ExecutiveService::run_publisher_thread() {
  std::uint32_t seen = outbox_seq_.load(std::memory_order_acquire);
  while (!stopping()) {
    outbox_seq_.wait(seen, std::memory_order_acquire);
    seen = outbox_seq_.load(std::memory_order_acquire);
    publish_outbox();
  }
}

int ExecutiveService::publish_outbox() {
  int written = 0;
  const StatusOut st = status_out_.load();
  if (st.serial != status_written_) {
    status_written_ = st.serial;
    if (dds_->status.write(st.msg) != DDS_RETCODE_OK) publisher_write_errors_.fetch_add(1, std::memory_order_relaxed);
    ++written;
  }
  ReplanOut rq = replan_out_.load();
  if (rq.serial != replan_written_) {
    replan_written_ = rq.serial;
    rq.msg.avoid._buffer = rq.avoid;
    rq.msg.avoid._maximum = static_cast<std::uint32_t>(kMaxThreats);
    rq.msg.avoid._release = false;
    if (dds_->replan.write(rq.msg) != DDS_RETCODE_OK) publisher_write_errors_.fetch_add(1, std::memory_order_relaxed);
    ++written;
  }
  return written;
}

void ExecutiveService::run_supervisor_thread() {
  while (!stopping()) {
    dds_->supervisor_ws.wait(DDS_MSECS(100));
    if (stopping()) break;
    poll_missions();
    collect_returned();
    print_log();
  }
  collect_returned();
  print_log();
}

// ---- supervisor ---------------------------------------------------------------------------------

int ExecutiveService::poll_missions() {
  int posted = 0;
  dds_->mission.take_each([&](const hexnav_msg_MissionRequest& m, const dds_sample_info_t& info) {
    // A disposed mission (no data) changes nothing: the current one flies on.
    if (!info.valid_data || m.vehicle_id != opts_.vehicle_id) return;
    if (mission_seen_ && m.mission_id == last_mission_seen_) return;  // the same mission again
    mission_seen_ = true;
    last_mission_seen_ = m.mission_id;
    const auto reject = [&](const std::string& text) {
      rejected_missions_.fetch_add(1, std::memory_order_relaxed);
      auto note = std::make_unique<ErrorNote>();
      note->text.add(text);
      error_notes_.post(std::move(note));
      if (opts_.log) log_line("mission " + std::to_string(m.mission_id) + " rejected, the current mission continues: " + text);
    };
    try {
      Result<Scenario> scenario = dds::scenario_from_request(m);
      if (!scenario) return reject(scenario.error().to_string());
      Result<ExecutiveConfig> config = ExecutiveConfig::from_overrides(scenario->uav, scenario->source);
      if (!config) return reject(config.error().to_string());
      ExecutiveConfig c = *config;
      // Every pop-up a ReplanRequest can carry (idl/replan_request.idl), whatever the scenario.
      c.popup_capacity = kMaxThreats;
      if (auto bad = c.validate()) return reject(dds::describe(m) + ".uav: " + *bad);
      auto mission = std::make_unique<Mission>();
      mission->mission_id = m.mission_id;
      mission->name = scenario->name;
      mission->config = c;
      mission->limits = StateLimits::from(c, scenario->map.grid());
      mission->exec = std::make_unique<Executive>(scenario->map, c);
      mission->key_nodes.resize(static_cast<std::size_t>(c.max_key_nodes));
      mission->period_ns = to_ns(c.idwa.control_period_s);
      const Grid& g = scenario->map.grid();
      std::ostringstream what;
      what << "mission " << m.mission_id << " accepted (" << scenario->name << ": " << g.rows() << "x" << g.cols() << " "
           << (g.layout() == Layout::hex ? "hex" : "square8") << ", " << g.spacing_m() << " m, " << scenario->uav.size()
           << " uav overrides, control period " << c.idwa.control_period_s << " s)";
      if (std::unique_ptr<Mission> replaced = missions_.post(std::move(mission))) {
        what << "; mission " << replaced->mission_id << " replaced before it flew";
      }
      ++posted;
      if (opts_.log) log_line(what.str());
    } catch (const std::exception& e) {
      reject(dds::describe(m) + ": could not build the mission: " + e.what());
    }
  });
  return posted;
}

void ExecutiveService::collect_returned() {
  missions_.collect();
  error_notes_.collect();
}

void ExecutiveService::print_log() {
  const std::int64_t now = monotonic_ns();
  if (now - log_window_start_ns_ >= kSecond_ns) {
    if (log_suppressed_ > 0 && opts_.log) log_line(std::to_string(log_suppressed_) + " log lines suppressed (rate limit)");
    log_window_start_ns_ = now;
    log_lines_in_window_ = 0;
    log_suppressed_ = 0;
  }
  const auto line = [&](const std::string& s) {
    if (!opts_.log) return;
    if (log_lines_in_window_ >= 20) {
      ++log_suppressed_;
      return;
    }
    ++log_lines_in_window_;
    log_line(s);
  };
  LoopEvent e;
  while (events_->pop(e)) {
    const std::string at = fmt_t(e.t_s) + " tick " + std::to_string(e.tick) + ": ";
    switch (e.kind) {
      case LoopEvent::Kind::mission_started:
        line("mission " + std::to_string(e.a) + " swapped in at a tick boundary");
        break;
      case LoopEvent::Kind::path_flown:
        line("flying plan " + std::to_string(e.a) + " (" + std::to_string(e.b) + " key nodes)");
        break;
      case LoopEvent::Kind::path_unavailable:
        line(at + "plan " + std::to_string(e.a) + ": the planner has no path, holding (" + std::string(e.text.view()) + ")");
        break;
      case LoopEvent::Kind::no_plan:
        line("plan " + std::to_string(e.a) + ": the mission has no initial path (" + std::string(e.text.view()) + ")");
        break;
      case LoopEvent::Kind::replan_requested:
        line(at + "replan request " + std::to_string(e.a) + " (" + to_string(e.reason) + ", " + std::to_string(e.b) +
             " pop-ups to avoid)");
        break;
      case LoopEvent::Kind::mode_changed:
        line(at + "mode " + to_string(e.from_mode) + (e.from_reason != Reason::none ? std::string("/") + to_string(e.from_reason) : "") +
             " -> " + to_string(e.mode) + (e.reason != Reason::none ? std::string("/") + to_string(e.reason) : ""));
        break;
      case LoopEvent::Kind::sync_timeout:
        line(at + "lockstep sync timed out, stepping without " + std::string(e.text.view()));
        break;
      case LoopEvent::Kind::seq_restarted:
        line(at + "vehicle state numbering restarted: seq " + std::to_string(e.b) + " accepted after " +
             std::to_string(ExecutiveService::kSeqRestartSamples) + " increasing states below the last accepted " +
             std::to_string(e.a));
        break;
      case LoopEvent::Kind::period_mismatch:
        line(at + "SimClock.period_ns " + std::to_string(e.a) + " is not the mission's control period (" + std::to_string(e.b) +
             " ns): stepping on the mission's");
        break;
      case LoopEvent::Kind::sim_finished:
        line(at + "the simulator finished mission " + std::to_string(e.a));
        break;
    }
  }
  const Telemetry t = telemetry_.load();
  // Rejections by counter deltas, at most one line per kind per second.
  const struct {
    std::uint64_t now, before;
    const char* what;
    const ErrorText* last;
  } kinds[3] = {{t.counters.rejected_states, logged_.counters.rejected_states, "vehicle states", &t.last_state_error},
                {t.counters.rejected_paths, logged_.counters.rejected_paths, "global paths", &t.last_path_error},
                {t.counters.rejected_threats, logged_.counters.rejected_threats, "threat reports", &t.last_threat_error}};
  std::uint64_t* logged_counts[3] = {&logged_.counters.rejected_states, &logged_.counters.rejected_paths,
                                     &logged_.counters.rejected_threats};
  for (int i = 0; i < 3; ++i) {
    if (kinds[i].now == kinds[i].before || now - last_rejection_log_ns_[i] < kSecond_ns) continue;
    line(std::to_string(kinds[i].now - kinds[i].before) + " " + kinds[i].what + " rejected (" + std::to_string(kinds[i].now) +
         " in all); last: " + std::string(kinds[i].last->view()));
    *logged_counts[i] = kinds[i].now;
    last_rejection_log_ns_[i] = now;
  }
  if (t.overruns != logged_.overruns) {
    line(std::to_string(t.overruns - logged_.overruns) + " overruns (" + std::to_string(t.overruns) + " in all, " +
         std::to_string(t.skipped_releases) + " releases skipped)");
    logged_.overruns = t.overruns;
  }
  if (t.write_errors != logged_.write_errors) {
    line(std::to_string(t.write_errors - logged_.write_errors) + " DDS writes failed (" + std::to_string(t.write_errors) + " in all)");
    logged_.write_errors = t.write_errors;
  }
  if (t.events_dropped != logged_.events_dropped) {
    line(std::to_string(t.events_dropped - logged_.events_dropped) + " loop events dropped (log ring full)");
    logged_.events_dropped = t.events_dropped;
  }
}

// ---- loop -----------------------------------------------------------------------------------------

void ExecutiveService::emit(const LoopEvent& e) noexcept {
  if (!events_->push(e)) events_dropped_.fetch_add(1, std::memory_order_relaxed);
}

void ExecutiveService::set_error(ErrorText& kind_error, const ErrorText& text) noexcept {
  kind_error = text;
  last_error_ = text;
}

std::uint32_t ExecutiveService::outstanding_request() const noexcept {
  if (current_ == nullptr) return 0;
  const std::uint32_t id = current_->exec->replan_request().id;
  // The answer to request k is plan 1 + k.
  return id > 0 && 1 + id > last_plan_id_ ? id : 0;
}

ServiceCounters ExecutiveService::counters() const noexcept {
  ServiceCounters c = counters_;
  c.rejected_missions = rejected_missions_.load(std::memory_order_relaxed);
  c.stale_ticks = base_stale_ticks_ + (current_ != nullptr ? current_->exec->counters().stale_ticks : 0);
  c.fallbacks = base_fallbacks_ + (current_ != nullptr ? current_->exec->idwa().counters().fallbacks : 0);
  return c;
}

void ExecutiveService::poll_inputs(double now_s) noexcept {
  swap_in_mission();
  take_error_notes();
  take_paths();
  take_threats();
  take_states(now_s);
}

void ExecutiveService::swap_in_mission() noexcept {
  Mission* fresh = missions_.take();
  if (fresh == nullptr) return;
  Mission* old = current_;
  if (old != nullptr) {
    base_stale_ticks_ += old->exec->counters().stale_ticks;
    base_fallbacks_ += old->exec->idwa().counters().fallbacks;
  }
  current_ = fresh;
  missions_.give_back(old);  // freed by the supervisor
  period_ns_ = fresh->period_ns;
  period_s_ = fresh->config.idwa.control_period_s;
  limits_ = fresh->limits;
  // A new mission starts its own numbering (docs/dds.md#identity-and-numbering).
  state_seq_ = 0;
  seen_state_seq_ = 0;
  max_generation_ = 0;
  last_plan_id_ = 0;
  flown_plan_id_ = 0;
  seen_plan_id_ = 0;
  last_mode_ = Mode::idle;
  last_reason_ = Reason::none;
  // The threats known now are the new executive's too.
  for (int i = 0; i < threat_count_; ++i) {
    if (!fresh->exec->report_popup(threats_[i].id, threats_[i].center_m, threats_[i].radius_m)) ++counters_.rejected_threats;
  }
  LoopEvent e;
  e.kind = LoopEvent::Kind::mission_started;
  e.a = fresh->mission_id;
  e.t_s = now_s_;
  emit(e);
  // Its path may have come first.
  const hexnav_msg_GlobalPath& parked = *dds_->path.latest_buffer();
  if (path_parked_ && parked.mission_id == fresh->mission_id) {
    path_parked_ = false;
    seen_plan_id_ = parked.plan_id;
    apply_path(parked);
  }
}

void ExecutiveService::take_error_notes() noexcept {
  ErrorNote* note = error_notes_.take();
  if (note == nullptr) return;
  last_error_ = note->text;
  error_notes_.give_back(note);
}

void ExecutiveService::take_paths() noexcept {
  dds::Reader<hexnav_msg_GlobalPath>& r = dds_->path;
  dds_sample_info_t info;
  while (r.take_one(r.scratch_buffer(), info) > 0) {
    if (!info.valid_data) continue;
    const hexnav_msg_GlobalPath& m = *r.scratch_buffer();
    if (m.vehicle_id != opts_.vehicle_id) continue;
    if (current_ != nullptr && m.mission_id == current_->mission_id) {
      seen_plan_id_ = std::max(seen_plan_id_, m.plan_id);
      apply_path(m);
    } else {
      // Another mission's path (or none flies yet): keep the newest until its mission comes.
      r.latest_buffer().swap(r.scratch_buffer());
      path_parked_ = true;
    }
  }
}

void ExecutiveService::apply_path(const hexnav_msg_GlobalPath& m) noexcept {
  PathContext ctx;
  ctx.vehicle_id = opts_.vehicle_id;
  ctx.mission_id = current_->mission_id;
  ctx.last_plan_id = last_plan_id_;
  ctx.outstanding_request_id = outstanding_request();
  ctx.max_key_nodes = current_->config.max_key_nodes;
  const PathResult res = check_path(m, ctx);
  Executive& ex = *current_->exec;
  LoopEvent e;
  e.t_s = now_s_;
  e.tick = last_tick_;
  e.a = m.plan_id;
  switch (res.action) {
    case PathAction::fly: {
      const std::span<const Vec2> nodes = key_nodes(m, current_->key_nodes);
      const char* why = nullptr;
      if (!ex.set_path(nodes, &why)) {
        ++counters_.rejected_paths;
        BadField r;
        r.field = "key_nodes_m";
        r.what = why;
        describe_rejection(scratch_error_, m, r);
        set_error(last_path_error_, scratch_error_);
        return;
      }
      last_plan_id_ = flown_plan_id_ = m.plan_id;
      e.kind = LoopEvent::Kind::path_flown;
      e.b = nodes.size();
      emit(e);
      return;
    }
    case PathAction::unavailable:
      ex.path_unavailable();
      last_plan_id_ = m.plan_id;
      e.kind = LoopEvent::Kind::path_unavailable;
      e.text.add(m.reason);
      emit(e);
      return;
    case PathAction::no_plan:
      last_plan_id_ = m.plan_id;
      e.kind = LoopEvent::Kind::no_plan;
      e.text.add(m.reason);
      emit(e);
      return;
    case PathAction::other_mission:
    case PathAction::ignored:
      return;
    case PathAction::rejected:
      ++counters_.rejected_paths;
      describe_rejection(scratch_error_, m, res.why);
      set_error(last_path_error_, scratch_error_);
      return;
  }
}

void ExecutiveService::take_threats() noexcept {
  batch_count_ = 0;
  dds_->threat.take_each([this](const hexnav_msg_ThreatReport& m, const dds_sample_info_t& info) {
    if (info.valid_data) max_generation_ = std::max(max_generation_, m.generation);
    const ThreatResult res = check_threat(m, info);
    if (res.action == ThreatAction::keep) return;
    if (res.action == ThreatAction::rejected) {
      ++counters_.rejected_threats;
      describe_rejection(scratch_error_, m, res.why);
      set_error(last_threat_error_, scratch_error_);
      return;
    }
    if (batch_count_ == kThreatBatch) flush_threats();
    ThreatChange& c = threat_batch_[static_cast<std::size_t>(batch_count_++)];
    c.withdraw = res.action == ThreatAction::withdraw;
    c.id = m.threat_id;
    c.center_m = {m.center_m.x_m, m.center_m.y_m};
    c.radius_m = m.radius_m;
    // Withdrawals after every report of the batch: an instance's state is its latest.
    c.generation = c.withdraw ? ~0ULL : m.generation;
  });
  flush_threats();
}

void ExecutiveService::flush_threats() noexcept {
  // In the order they were written (generation), whatever order the reader returned the
  // instances in: the executive's pop-up table then matches `hexnav fly`'s.
  // Insertion sort: stable, in place (std::stable_sort may allocate), and batches are short.
  ThreatChange* b = threat_batch_.get();
  for (int i = 1; i < batch_count_; ++i) {
    const ThreatChange c = b[i];
    int j = i;
    for (; j > 0 && b[j - 1].generation > c.generation; --j) b[j] = b[j - 1];
    b[j] = c;
  }
  for (int i = 0; i < batch_count_; ++i) apply_threat(b[i]);
  batch_count_ = 0;
}

void ExecutiveService::apply_threat(const ThreatChange& c) noexcept {
  int slot = -1;
  for (int i = 0; i < threat_count_; ++i) {
    if (threats_[i].id == c.id) slot = i;
  }
  if (c.withdraw) {
    if (slot < 0) return;
    threats_[slot] = threats_[threat_count_ - 1];
    --threat_count_;
    if (current_ != nullptr) current_->exec->withdraw_popup(c.id);
    return;
  }
  const auto refuse = [&](const char* why) {
    ++counters_.rejected_threats;
    scratch_error_.clear();
    scratch_error_.add("threat_report(threat ").add_int(c.id).add(").threat_id: ").add(why);
    set_error(last_threat_error_, scratch_error_);
  };
  if (slot < 0) {
    if (threat_count_ >= kMaxThreats) return refuse("more than 64 threats known at once");
    slot = threat_count_++;
  }
  threats_[slot] = {c.id, c.center_m, c.radius_m};
  if (current_ != nullptr && !current_->exec->report_popup(c.id, c.center_m, c.radius_m)) refuse("the executive refused it");
}

void ExecutiveService::take_states(double now_s) noexcept {
  const bool by_arrival = opts_.loop == LoopKind::realtime;
  dds_->state.take_each([&](const hexnav_msg_VehicleState& m, const dds_sample_info_t& info) {
    if (!info.valid_data || m.vehicle_id != opts_.vehicle_id) return;
    seen_state_seq_ = std::max(seen_state_seq_, m.seq);
    VehicleState s;
    StateResult res = to_core(m, opts_.vehicle_id, state_seq_, limits_, s);
    if (res.verdict == Verdict::rejected && std::strcmp(res.why.field, "seq") == 0) {
      // Valid but numbered at or below the last accepted state: stale or a duplicate, unless
      // the stream restarted its numbering (a rebooted autopilot). kSeqRestartSamples in a
      // row, each above the one before, are taken as a new stream: the last one is accepted.
      seq_restart_run_ = (seq_restart_run_ > 0 && m.seq > seq_restart_last_) ? seq_restart_run_ + 1 : 1;
      seq_restart_last_ = m.seq;
      if (seq_restart_run_ >= kSeqRestartSamples) {
        LoopEvent e;
        e.kind = LoopEvent::Kind::seq_restarted;
        e.tick = last_tick_;
        e.a = state_seq_;
        e.b = m.seq;
        e.t_s = now_s_;
        emit(e);
        res = to_core(m, opts_.vehicle_id, 0, limits_, s);
      }
    }
    if (res.verdict == Verdict::rejected) {
      ++counters_.rejected_states;
      describe_rejection(scratch_error_, m, res.why);
      set_error(last_state_error_, scratch_error_);
      return;
    }
    if (res.verdict != Verdict::accepted) return;
    seq_restart_run_ = 0;
    state_ = s;
    has_state_ = true;
    state_seq_ = m.seq;
    // Real time: stamped by arrival on the executive's clock (hosts' clocks are not
    // synchronised). Lockstep: the simulator's mission time, on the tick grid.
    state_stamp_s_ = by_arrival ? now_s : mission_time_s(m.stamp_ns, period_ns_, period_s_);
  });
}

void ExecutiveService::tick(std::uint64_t tick, double now_s, std::int64_t stamp_ns) noexcept {
  const std::int64_t t0 = monotonic_ns();
  now_s_ = now_s;
  last_tick_ = tick;
  poll_inputs(now_s);
  ++ticks_;
  if (current_ != nullptr) {
    Executive& ex = *current_->exec;
    ExecutiveInputs in;
    in.now_s = now_s;
    in.has_state = has_state_;
    in.state = state_;
    in.state_stamp_s = state_stamp_s_;
    const ExecutiveOutput& out = ex.step(in);
    const bool blind = !has_state_ || out.reason == Reason::state_stale || out.reason == Reason::state_invalid;
    CommandContext cc;
    cc.vehicle_id = opts_.vehicle_id;
    cc.stamp_ns = stamp_ns;
    cc.seq = ++command_seq_;
    cc.state_seq = blind ? 0 : state_seq_;
    cc.tick = tick;
    cc.plan_id = flown_plan_id_;
    cc.replan_request_id = ex.replan_request().id;
    cc.cycle_us = static_cast<float>(static_cast<double>(monotonic_ns() - t0) / 1e3);
    fill_command(dds_->command_sample, out, cc);
    if (dds_->command.write(dds_->command_sample) == DDS_RETCODE_OK) {
      ++commands_;
    } else {
      ++write_errors_;
    }
    if (out.replan_requested) {
      // Handed to the publisher thread: Cyclone allocates a serialised sample for every write
      // larger than its 256-byte pool entries, and a ReplanRequest with pop-ups is.
      ReplanOut& rq = *replan_scratch_;
      rq.msg.avoid._buffer = rq.avoid;
      rq.msg.avoid._maximum = static_cast<std::uint32_t>(kMaxThreats);
      rq.msg.avoid._release = false;
      fill_replan_request(rq.msg, opts_.vehicle_id, current_->mission_id, ex.replan_request(), ex.known_popups(),
                          current_->config.idwa.safety_radius_m);
      rq.msg.avoid._buffer = nullptr;  // the publisher points it at its own copy
      rq.serial = ++replan_serial_;
      replan_out_.store(rq);
      wake_publisher();
      LoopEvent e;
      e.kind = LoopEvent::Kind::replan_requested;
      e.tick = tick;
      e.t_s = now_s;
      e.a = ex.replan_request().id;
      e.b = rq.msg.avoid._length;
      e.reason = ex.replan_request().reason;
      emit(e);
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
      emit(e);
      last_mode_ = out.mode;
      last_reason_ = out.reason;
    }
  }
  publish_status(false);
  record_work(monotonic_ns() - t0);
  publish_telemetry();
}

void ExecutiveService::record_work(std::int64_t work_ns) noexcept {
  work_hist_.record(work_ns);
  last_work_us_ = static_cast<float>(static_cast<double>(work_ns) / 1e3);
  work_window_.add(last_work_us_);
}

void ExecutiveService::publish_status(bool force) noexcept {
  const std::int64_t wall = monotonic_ns();
  const std::uint64_t mission = current_ != nullptr ? current_->mission_id : 0;
  const Mode mode = current_ != nullptr ? current_->exec->last().mode : Mode::idle;
  const Reason reason = current_ != nullptr ? current_->exec->last().reason : Reason::none;
  const bool changed = mission != published_mission_ || flown_plan_id_ != published_plan_ || mode != published_mode_ ||
                       reason != published_reason_;
  if (!force && !changed && wall < next_status_ns_) return;
  next_status_ns_ = wall + status_period_ns_;
  StatusContext ctx;
  ctx.vehicle_id = opts_.vehicle_id;
  ctx.stamp_ns = to_ns(now_s_);
  ctx.mission_id = mission;
  ctx.exec = current_ != nullptr ? current_->exec.get() : nullptr;
  ctx.loop = opts_.loop == LoopKind::lockstep ? hexnav_msg_LOOP_LOCKSTEP : hexnav_msg_LOOP_REALTIME;
  ctx.realtime_sched = realtime_sched_;
  ctx.memory_locked = memory_locked_;
  ctx.plan_id = flown_plan_id_;
  ctx.period_s = static_cast<float>(period_s_);
  ctx.window_ticks = static_cast<std::uint32_t>(work_window_.size());
  ctx.cycle.cycles = work_hist_.count();
  ctx.cycle.overruns = overruns_;
  ctx.cycle.last_us = last_work_us_;
  ctx.cycle.p50_us = work_window_.percentile(0.5);
  ctx.cycle.p99_us = work_window_.percentile(0.99);
  ctx.cycle.max_us = static_cast<float>(work_hist_.max_us());
  ctx.cycle.jitter_p99_us = jitter_window_.percentile(0.99);
  ctx.cycle.jitter_max_us = static_cast<float>(jitter_hist_.max_us());
  ctx.counters = counters();
  dds_liveliness_changed_status_t live{};
  ctx.planner_alive = dds_get_liveliness_changed_status(dds_->planner.handle(), &live) == DDS_RETCODE_OK && live.alive_count > 0;
  ctx.last_error = last_error_.c_str();
  StatusOut& out = *status_scratch_;
  fill_status(out.msg, ctx);
  out.serial = ++statuses_;
  // Written by the publisher thread (an ExecutiveStatus is larger than Cyclone's 256-byte
  // serialised-sample pool entries: writing it allocates).
  status_out_.store(out);
  wake_publisher();
  published_mission_ = mission;
  published_plan_ = flown_plan_id_;
  published_mode_ = mode;
  published_reason_ = reason;
}

void ExecutiveService::publish_telemetry() noexcept {
  Telemetry t;
  t.ticks = ticks_;
  t.commands = commands_;
  t.statuses = statuses_;
  t.mission_id = current_ != nullptr ? current_->mission_id : 0;
  t.plan_id = flown_plan_id_;
  t.mode = current_ != nullptr ? current_->exec->last().mode : Mode::idle;
  t.reason = current_ != nullptr ? current_->exec->last().reason : Reason::none;
  t.now_s = now_s_;
  t.counters = counters();
  t.overruns = overruns_;
  t.skipped_releases = skipped_releases_;
  t.events_dropped = events_dropped_.load(std::memory_order_relaxed);
  t.write_errors = write_errors_ + publisher_write_errors_.load(std::memory_order_relaxed);
  t.last_error = last_error_;
  t.last_state_error = last_state_error_;
  t.last_path_error = last_path_error_;
  t.last_threat_error = last_threat_error_;
  telemetry_.store(t);
}

// ---- statistics --------------------------------------------------------------------------------

RunStats ExecutiveService::run_stats() const noexcept {
  RunStats s;
  s.cycles = work_hist_.count();
  s.overruns = overruns_;
  s.skipped_releases = skipped_releases_;
  s.work_p50_us = work_hist_.percentile_us(0.5);
  s.work_p99_us = work_hist_.percentile_us(0.99);
  s.work_max_us = work_hist_.max_us();
  s.work_mean_us = work_hist_.mean_us();
  s.jitter_p50_us = jitter_hist_.percentile_us(0.5);
  s.jitter_p99_us = jitter_hist_.percentile_us(0.99);
  s.jitter_max_us = jitter_hist_.max_us();
  s.realtime_sched = realtime_sched_;
  s.memory_locked = memory_locked_;
  s.counters = counters();
  return s;
}

std::string ExecutiveService::stats_text() const {
  const RunStats s = run_stats();
  const auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  char jitter[128];
  if (opts_.loop == LoopKind::realtime) {
    std::snprintf(jitter, sizeof jitter, "jitter us p50 %.1f p99 %.1f max %.1f", s.jitter_p50_us, s.jitter_p99_us, s.jitter_max_us);
  } else {
    std::snprintf(jitter, sizeof jitter, "no jitter in lockstep");
  }
  const auto privilege = [](bool requested, bool granted) { return !requested ? "not requested" : granted ? "granted" : "NOT granted"; };
  char b[768];
  std::snprintf(b, sizeof b,
                "%llu cycles (%s), %llu overruns, %llu releases skipped; work us p50 %.1f p99 %.1f max %.1f mean %.1f; %s; "
                "SCHED_FIFO %s, mlockall %s; rejected: %llu states, %llu paths, %llu threats, %llu missions; %llu sync timeouts, "
                "%llu stale ticks, %llu fallbacks",
                u(s.cycles), to_string(opts_.loop), u(s.overruns), u(s.skipped_releases), s.work_p50_us, s.work_p99_us, s.work_max_us,
                s.work_mean_us, jitter, privilege(opts_.rt_priority > 0, s.realtime_sched), privilege(opts_.lock_memory, s.memory_locked),
                u(s.counters.rejected_states), u(s.counters.rejected_paths), u(s.counters.rejected_threats),
                u(s.counters.rejected_missions), u(s.counters.sync_timeouts), u(s.counters.stale_ticks), u(s.counters.fallbacks));
  return b;
}

std::string ExecutiveService::stats_json() const {
  const RunStats s = run_stats();
  nlohmann::ordered_json j;
  j["cycles"] = s.cycles;
  j["overruns"] = s.overruns;
  j["skipped_releases"] = s.skipped_releases;
  j["work_us"] = {{"p50", s.work_p50_us}, {"p99", s.work_p99_us}, {"max", s.work_max_us}, {"mean", s.work_mean_us}};
  // Lockstep has no deadlines: zeros, and jitter_measured says so.
  j["jitter_us"] = {{"p50", s.jitter_p50_us}, {"p99", s.jitter_p99_us}, {"max", s.jitter_max_us}};
  j["jitter_measured"] = opts_.loop == LoopKind::realtime;
  j["realtime_sched"] = s.realtime_sched;
  j["memory_locked"] = s.memory_locked;
  j["rejected"] = {{"states", s.counters.rejected_states},
                   {"paths", s.counters.rejected_paths},
                   {"threats", s.counters.rejected_threats},
                   {"missions", s.counters.rejected_missions}};
  j["sync_timeouts"] = s.counters.sync_timeouts;
  j["stale_ticks"] = s.counters.stale_ticks;
  j["fallbacks"] = s.counters.fallbacks;
  j["loop"] = to_string(opts_.loop);
  j["speed"] = opts_.speed;
  j["period_s"] = period_s_;
  j["vehicle_id"] = opts_.vehicle_id;
  return j.dump(2) + "\n";
}

}  // namespace hexnav::executive::adapter
