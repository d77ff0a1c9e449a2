#pragma once

// hexnav-executive: the executive core (IDWA, modes, replanning) on DDS topics
// (docs/executive.md#the-dds-service-hexnav-executive, docs/dds.md). ExecutiveService owns the
// DDS endpoints and three threads, and wires the units that do the work:
//   - the loop (real time, optionally SCHED_FIFO): each tick the InputStage takes the newest
//     mission, paths, threat reports and vehicle state into the service's ExecutiveRun (the
//     executive core's state across missions: the one threat table, the Executive flying now,
//     the counters); that Executive steps; the loop writes the
//     VelocityCommand and posts the ReplanRequest (when one was asked for) and, at the status
//     rate or on a change, the ExecutiveStatus to the Outbox; RunStatistics records the timing.
//     Paced by RealtimePacer (CLOCK_MONOTONIC deadlines) or LockstepPacer (SimClock). Once
//     running it never allocates, blocks (other than its own sleep/wait) or throws.
//   - the publisher (not real time): writes what the Outbox holds (Cyclone allocates to
//     serialise samples that large).
//   - the supervisor (not real time): the Supervisor builds missions from MissionRequest
//     (allocating) and posts them through the MissionChannel, frees what the loop gives back,
//     and logs what the loop reported through its EventRing and telemetry (spdlog).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <dds/dds.h>

#include "hexnav/common/param_table.hpp"
#include "hexnav/dds/qos.hpp"
#include "hexnav/executive/adapter/conversions.hpp"
#include "hexnav/executive/adapter/lockfree.hpp"
#include "hexnav/executive/adapter/loop_kind.hpp"
#include "hexnav/executive/adapter/pacer.hpp"
#include "hexnav/executive/adapter/run_stats.hpp"
#include "hexnav/executive/adapter/telemetry.hpp"

namespace hexnav::executive::adapter {

// Each number's range, unit and meaning is in service_params() (below), which validate(),
// hexnav-executive's options and the docs/executive.md#cli table come from.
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
  // GlobalPath.cells room reserved in the path buffers: a longer path still arrives, but its
  // buffer grows (allocates) in the loop once.
  std::uint32_t path_cells_capacity = 65536;
  // The deadline the VelocityCommand writer offers, in simulated seconds (wall: this / speed;
  // docs/dds.md#topics): the vehicle's reader must request at least this (hexnav-sim
  // --command-deadline, the same default).
  double command_deadline_s = dds::profile::kCommandDeadlineSimS;
  // Real time: offer command_deadline_s as the writer's DDS deadline QoS (hexnav-sim requests it
  // by default too; off: --no-deadline-qos). Lockstep offers none (its vehicle requests none).
  // The loop's allocations with it on are Cyclone's pool refills, as without it, bounded and
  // rare (executive_dds_alloc_tests runs both; docs/dds.md#topics has the numbers).
  bool deadline_qos = true;
  // Also publish ExecutiveStatus under ROS 2's conventions: topic rt/hexnav/executive_status,
  // keyless type hexnav_msgs::msg::dds_::ExecutiveStatus_ (docs/dds.md#ros-2-names).
  bool ros2_names = false;
  // How far a FlightCommand's seq may lead the last one taken and the executive's clock in
  // microseconds (docs/dds.md#commands): one beyond is rejected, so no command can make every
  // later one stale.
  std::uint64_t command_seq_window = kDefaultCommandSeqWindow;
  // What a ThreatReport may claim and one source may hold (docs/executive.md#threats).
  ThreatLimits threat_limits;
  bool log = true;             // the supervisor logs (spdlog logger "hexnav-executive")
  // Called on the loop thread once, after its scheduling request and before its first tick:
  // per-thread set-up a deployment needs (CPU affinity, a thread name, per-thread accounting).
  // It runs before the loop is real-time-clean: it may allocate.
  std::function<void()> on_loop_thread;

  // Ok when usable, else an Error at the field and what is wrong (service_params()).
  Result<void> validate() const;
};

// The service's parameter table (common/param_table.hpp): the numeric options' ranges, the
// flags that set them and their help, ServiceOptions::validate(), and the generated
// docs/executive.md#cli table (`hexnav params executive_service --markdown`).
const params::Table<ServiceOptions>& service_params();

}  // namespace hexnav::executive::adapter
namespace hexnav::executive {
class ExecutiveRun;
}  // namespace hexnav::executive
namespace hexnav::executive::adapter {

class InputStage;
class Outbox;
class Supervisor;
class EventRing;
struct MissionChannel;

class ExecutiveService {
 public:
  // Creates the participant on options.domain, the topics, readers and writers (throws
  // hexnav::dds::DdsError) and every buffer the loop uses. Starts no thread. Options must
  // validate() (std::invalid_argument otherwise).
  explicit ExecutiveService(const ServiceOptions& options);
  ~ExecutiveService();
  ExecutiveService(const ExecutiveService&) = delete;
  ExecutiveService& operator=(const ExecutiveService&) = delete;

  // Locks memory (if asked), starts the supervisor, the publisher and the loop thread and
  // returns once the loop thread has asked for its scheduling (privileges() then says what it got).
  void start();
  // Asks the threads to stop (any thread; not from a signal handler) and returns at once.
  void stop() noexcept;
  // Waits for the threads.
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

  // The loop's snapshot after its last tick (any thread).
  Telemetry telemetry() const noexcept { return telemetry_.load(); }
  // The control period of the current mission (0.1 s before one); any thread.
  double period_s() const noexcept { return telemetry().period_s; }
  // The run's timing and counters: valid after join() (or when the threads never ran).
  RunStats run_stats() const noexcept;
  std::string stats_text() const;
  std::string stats_json() const;

  const ServiceOptions& options() const { return opts_; }

 private:
  struct Endpoints;
  class Sync;

  void run_loop_thread();
  void run_realtime() noexcept;
  void run_lockstep() noexcept;
  void run_supervisor_thread();
  void run_publisher_thread();
  int publish_outbox();

  void poll_inputs() noexcept;
  void tick(std::uint64_t tick, double now_s, std::int64_t stamp_ns) noexcept;
  void step_mission(Executive& ex, std::uint64_t tick, double now_s, std::int64_t stamp_ns, std::int64_t t0) noexcept;
  void publish_status(bool force) noexcept;
  void publish_telemetry() noexcept;
  ServiceCounters counters() const noexcept;
  RunReport report() const noexcept;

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

  // The units, and what joins them.
  std::unique_ptr<MissionChannel> channel_;  // supervisor -> loop
  std::unique_ptr<EventRing> events_;        // loop -> supervisor
  std::unique_ptr<Supervisor> supervisor_;   // the supervisor thread's
  std::unique_ptr<ExecutiveRun> run_;        // the loop's: state across missions, fed by input_
  std::unique_ptr<InputStage> input_;        // the loop's
  std::unique_ptr<Outbox> outbox_;           // loop -> publisher
  RunStatistics stats_;                      // the loop's
  RealtimePacer realtime_;
  LockstepPacer lockstep_;
  SeqLock<Telemetry> telemetry_;             // loop -> anyone

  // ---- loop state (the loop thread only) ----
  std::uint64_t command_seq_ = 0;
  std::uint64_t commands_ = 0;
  std::uint64_t write_errors_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t sync_timeouts_ = 0;
  bool answered_tick_ = false;          // lockstep: a command was written for the tick stepped last
  std::uint64_t resent_commands_ = 0;   // lockstep: it written again for the simulator's repeat
  double now_s_ = 0.0;
  std::int64_t next_status_ns_ = 0;
  std::int64_t status_period_ns_ = 500'000'000;
  std::uint64_t published_mission_ = ~0ULL;
  std::uint32_t published_plan_ = ~0U;
  Mode published_mode_ = Mode::idle;
  Reason published_reason_ = Reason::none;
  std::uint64_t published_ack_ = 0;
  std::uint64_t stepped_serial_ = 0;  // the input stage's mission serial the modes below are of
  Mode last_mode_ = Mode::idle;
  Reason last_reason_ = Reason::none;
};

}  // namespace hexnav::executive::adapter
