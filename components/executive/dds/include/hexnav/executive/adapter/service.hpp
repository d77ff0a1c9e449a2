#pragma once

// hexnav-executive: the executive core (IDWA, modes, replanning) on DDS topics
// (docs/executive.md#the-dds-service-hexnav-executive, docs/dds.md).
//
// Three threads:
//   - the loop (real time, optionally SCHED_FIFO): each tick takes the newest path, threat
//     reports and vehicle state, steps the Executive, writes the VelocityCommand, and fills the
//     ReplanRequest (when it asked for one) and, at the status rate or on a change, the
//     ExecutiveStatus for the publisher. Paced by CLOCK_MONOTONIC deadlines (real time) or by
//     SimClock (lockstep). Once running it never allocates, blocks (other than its own
//     sleep/wait) or throws.
//   - the publisher (not real time): writes the ExecutiveStatus and ReplanRequest samples the
//     loop hands it (lock-free): Cyclone allocates to serialise samples that large.
//   - the supervisor (not real time): reads MissionRequest, builds the map, config and a new
//     Executive (allocating), hands it to the loop through a lock-free mailbox and frees the
//     one it gets back; prints the log lines (rate-limited) the loop reports through a ring.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/adapter/lockfree.hpp"
#include "hexnav/executive/executive.hpp"
#include "hexnav/rt/histogram.hpp"

namespace hexnav::executive::adapter {

enum class LoopKind : std::uint8_t { realtime, lockstep };
const char* to_string(LoopKind k);

struct ServiceOptions {
  dds_domainid_t domain = 0;
  std::uint32_t vehicle_id = 1;
  LoopKind loop = LoopKind::realtime;
  double speed = 1.0;          // real time: simulated seconds per wall second
  int rt_priority = 50;        // SCHED_FIFO priority of the loop thread; 0: do not ask
  bool lock_memory = true;     // mlockall(MCL_CURRENT | MCL_FUTURE) at start()
  double status_hz = 2.0;      // ExecutiveStatus rate (wall), besides every change
  double exit_after_s = 0.0;   // run(): stop after this many wall seconds; 0: until stop()
  std::string stats_json;      // run(): write the run's timing here at the end (empty: don't)
  double sync_timeout_s = 2.0; // lockstep: the longest wait for what SimClock announced (wall)
  int window_ticks = 100;      // ticks in ExecutiveStatus' p50/p99 window
  // GlobalPath.cells room reserved in the path reader's buffers: a longer path still arrives,
  // but Cyclone grows the buffer (allocates) in the loop once.
  std::uint32_t path_cells_capacity = 65536;
  bool log = true;             // the supervisor prints log lines on stderr

  // nullopt when usable, else "field: what is wrong".
  std::optional<std::string> validate() const;
};

// A snapshot the loop publishes after every tick (SeqLock: any thread may read it).
struct Telemetry {
  std::uint64_t ticks = 0;         // tick bodies run
  std::uint64_t commands = 0;      // VelocityCommands written
  std::uint64_t statuses = 0;      // ExecutiveStatus written
  std::uint64_t mission_id = 0;
  std::uint32_t plan_id = 0;
  Mode mode = Mode::idle;
  Reason reason = Reason::none;
  double now_s = 0.0;
  ServiceCounters counters;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_releases = 0;
  std::uint64_t events_dropped = 0;
  std::uint64_t write_errors = 0;  // DDS writes that failed (command, status, replan request)
  ErrorText last_error;
  ErrorText last_state_error;
  ErrorText last_path_error;
  ErrorText last_threat_error;
};

// The whole run's timing (written by the loop; read after it stopped).
struct RunStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_releases = 0;
  double work_p50_us = 0, work_p99_us = 0, work_max_us = 0, work_mean_us = 0;
  double jitter_p50_us = 0, jitter_p99_us = 0, jitter_max_us = 0;
  bool realtime_sched = false;
  bool memory_locked = false;
  ServiceCounters counters;
};

struct Mission;  // a mission built off the loop (service.cpp)

class ExecutiveService {
 public:
  // Creates the participant on options.domain, the topics, readers and writers (throws
  // hexnav::dds::DdsError) and every buffer the loop uses. Starts no thread. Options must
  // validate() (std::invalid_argument otherwise).
  explicit ExecutiveService(const ServiceOptions& options);
  ~ExecutiveService();
  ExecutiveService(const ExecutiveService&) = delete;
  ExecutiveService& operator=(const ExecutiveService&) = delete;

  // Locks memory (if asked), starts the supervisor and the loop thread and returns once the
  // loop thread has asked for its scheduling (privileges() then says what it got).
  void start();
  // Asks both threads to stop (any thread; not from a signal handler) and returns at once.
  void stop() noexcept;
  // Waits for both threads.
  void join();
  bool stopping() const noexcept { return stop_.load(std::memory_order_acquire); }
  // start(), then until stop(), exit_after_s or interrupted() (polled every ~100 ms; it may
  // block that long itself, e.g. in sigtimedwait), stop(), join(), write stats_json. For main().
  void run(const std::function<bool()>& interrupted = {});

  // Privileges, as the loop thread got them (after start()).
  const std::string& sched_detail() const { return sched_detail_; }
  const std::string& mlock_detail() const { return mlock_detail_; }
  bool realtime_sched() const { return realtime_sched_; }
  bool memory_locked() const { return memory_locked_; }

  // ---- The pieces the threads run, public for tests (call them from one thread at a time,
  //      and not while start()ed threads run them). ----
  // Supervisor: takes MissionRequests, builds accepted ones and posts them to the loop; frees
  // what the loop gave back. Returns the missions posted.
  int poll_missions();
  void collect_returned();
  // Supervisor: prints what the loop reported since the last call (rate-limited).
  void print_log();
  // Loop: takes the mission mailbox and every waiting sample (applying paths and threats,
  // validating states); now_s stamps states by arrival in real time. Never allocates.
  void poll_inputs(double now_s) noexcept;
  // Loop: one tick body: poll_inputs, step the Executive, write the command (and replan
  // request), publish the status when due or changed, record the work time. Without a mission
  // it only polls and publishes status. stamp_ns is the tick's time on the wire.
  void tick(std::uint64_t tick, double now_s, std::int64_t stamp_ns) noexcept;
  // Loop: hands ExecutiveStatus to the publisher now (force) or when due or when the mode,
  // reason, mission or plan changed.
  void publish_status(bool force) noexcept;
  // Publisher: writes what the loop handed over since the last call (status, replan request);
  // returns how many samples it wrote.
  int publish_outbox();

  Telemetry telemetry() const noexcept { return telemetry_.load(); }
  // Valid after join() (or when the threads never ran).
  RunStats run_stats() const noexcept;
  std::string stats_text() const;
  std::string stats_json() const;

  const ServiceOptions& options() const { return opts_; }
  // Vehicle states numbered at or below the last accepted one are rejected (stale,
  // duplicate); this many in a row, each above the one before, are a restarted stream.
  static constexpr int kSeqRestartSamples = 10;
  // The control period of the current mission (default 0.1 s before one).
  double period_s() const noexcept;

 private:
  struct Endpoints;
  struct ThreatEntry {
    std::int32_t id = -1;
    Vec2 center_m;
    double radius_m = 0.0;
  };
  struct ThreatChange {
    bool withdraw = false;
    std::int32_t id = -1;
    Vec2 center_m;
    double radius_m = 0.0;
    std::uint64_t generation = 0;
  };
  struct LoopEvent;

  void run_loop_thread();
  void run_realtime() noexcept;
  void run_lockstep() noexcept;
  void sync_wait(const hexnav_msg_SimClock& c) noexcept;
  bool synced(const hexnav_msg_SimClock& c) const noexcept;
  void run_supervisor_thread();
  void run_publisher_thread();
  void wake_publisher() noexcept;

  void swap_in_mission() noexcept;
  void take_paths() noexcept;
  void apply_path(const hexnav_msg_GlobalPath& m) noexcept;
  void take_threats() noexcept;
  void flush_threats() noexcept;
  void apply_threat(const ThreatChange& c) noexcept;
  void take_states(double now_s) noexcept;
  void take_error_notes() noexcept;
  void set_error(ErrorText& kind_error, const ErrorText& text) noexcept;
  void record_work(std::int64_t work_ns) noexcept;
  void publish_telemetry() noexcept;
  void emit(const LoopEvent& e) noexcept;
  ServiceCounters counters() const noexcept;
  std::uint32_t outstanding_request() const noexcept;

  ServiceOptions opts_;
  std::unique_ptr<Endpoints> dds_;
  std::atomic<bool> stop_{false};
  std::thread loop_thread_;
  std::thread supervisor_thread_;
  std::thread publisher_thread_;
  std::string sched_detail_ = "SCHED_FIFO: loop not started";
  std::string mlock_detail_ = "mlockall: not requested";
  bool realtime_sched_ = false;
  bool memory_locked_ = false;

  // Supervisor -> loop.
  Mailbox<Mission> missions_;
  struct ErrorNote {
    ErrorText text;
  };
  Mailbox<ErrorNote> error_notes_;
  std::atomic<std::uint64_t> rejected_missions_{0};
  // Loop -> supervisor.
  std::unique_ptr<SpscRing<LoopEvent, 256>> events_;
  std::atomic<std::uint64_t> events_dropped_{0};
  SeqLock<Telemetry> telemetry_;
  // Loop -> publisher: the samples too large for Cyclone to write without allocating.
  struct StatusOut {
    std::uint64_t serial = 0;
    hexnav_msg_ExecutiveStatus msg{};
  };
  struct ReplanOut {
    std::uint64_t serial = 0;
    hexnav_msg_ReplanRequest msg{};  // avoid points at `avoid` when written
    hexnav_msg_Disk avoid[kMaxThreats] = {};
  };
  SeqLock<StatusOut> status_out_;
  SeqLock<ReplanOut> replan_out_;
  std::atomic<std::uint32_t> outbox_seq_{0};
  std::unique_ptr<StatusOut> status_scratch_;  // the loop's, filled in place
  std::unique_ptr<ReplanOut> replan_scratch_;
  std::uint64_t replan_serial_ = 0;
  std::uint64_t status_written_ = 0;  // publisher's
  std::uint64_t replan_written_ = 0;

  // ---- Loop state (the loop thread only) ----
  Mission* current_ = nullptr;
  std::int64_t period_ns_ = 100'000'000;  // the current mission's control period
  double period_s_ = 0.1;
  // Vehicle state.
  bool has_state_ = false;
  VehicleState state_;
  double state_stamp_s_ = 0.0;
  std::uint64_t state_seq_ = 0;       // seq of the accepted state
  std::uint64_t seen_state_seq_ = 0;  // highest seq taken this mission (accepted or not)
  int seq_restart_run_ = 0;           // stale-seq states in a row, each above the one before
  std::uint64_t seq_restart_last_ = 0;
  StateLimits limits_;
  // Paths.
  bool path_parked_ = false;          // the path reader's latest buffer holds another mission's path
  std::uint32_t seen_plan_id_ = 0;    // highest plan_id taken for the current mission
  std::uint32_t last_plan_id_ = 0;    // newest plan flown or answered this mission
  std::uint32_t flown_plan_id_ = 0;   // the plan being flown
  // Threats.
  std::unique_ptr<ThreatEntry[]> threats_;
  int threat_count_ = 0;
  std::unique_ptr<ThreatChange[]> threat_batch_;
  int batch_count_ = 0;
  std::uint64_t max_generation_ = 0;
  // Counters and errors.
  ServiceCounters counters_;
  std::uint64_t base_stale_ticks_ = 0;  // of the missions before the current one
  std::uint64_t base_fallbacks_ = 0;
  ErrorText last_error_;
  ErrorText last_state_error_, last_path_error_, last_threat_error_;
  ErrorText scratch_error_;
  // Output and status.
  std::uint64_t command_seq_ = 0;
  std::uint64_t write_errors_ = 0;
  std::atomic<std::uint64_t> publisher_write_errors_{0};
  std::uint64_t ticks_ = 0;
  std::uint64_t commands_ = 0;
  std::uint64_t statuses_ = 0;
  double now_s_ = 0.0;
  std::uint64_t last_tick_ = 0;
  std::int64_t next_status_ns_ = 0;
  std::int64_t status_period_ns_ = 500'000'000;
  std::uint64_t published_mission_ = ~0ULL;
  std::uint32_t published_plan_ = ~0U;
  Mode published_mode_ = Mode::idle;
  Reason published_reason_ = Reason::none;
  Mode last_mode_ = Mode::idle;
  Reason last_reason_ = Reason::none;
  // Timing.
  rt::LatencyHistogram work_hist_;
  rt::LatencyHistogram jitter_hist_;
  rt::SlidingWindow work_window_;
  rt::SlidingWindow jitter_window_;
  float last_work_us_ = 0.0F;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_releases_ = 0;
  // Lockstep.
  bool have_clock_ = false;
  std::uint64_t clock_mission_ = 0;
  std::uint64_t clock_tick_ = 0;
  std::uint64_t finished_mission_ = 0;
  std::uint64_t period_warned_mission_ = 0;

  // ---- Supervisor state ----
  std::uint64_t last_mission_seen_ = 0;
  bool mission_seen_ = false;
  Telemetry logged_;
  std::int64_t log_window_start_ns_ = 0;
  int log_lines_in_window_ = 0;
  std::uint64_t log_suppressed_ = 0;
  std::int64_t last_rejection_log_ns_[3] = {0, 0, 0};
};

}  // namespace hexnav::executive::adapter
