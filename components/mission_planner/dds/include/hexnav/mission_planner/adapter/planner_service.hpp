#pragma once

// The mission planner as a DDS service (docs/mission-planner.md#the-dds-service-hexnav-mission-planner):
// reads hexnav/mission_request and hexnav/replan_request, writes hexnav/global_path and
// hexnav/planner_status, with the profile QoS of docs/dds.md.
//
// Two threads: the DDS thread waits on the readers, a stop guard and the status timer, takes
// samples and files them per vehicle; the worker plans (ICACO takes up to seconds, which must
// never stall the readers or the status). Per vehicle the service keeps only the latest mission
// and the latest replan request of it, and the worker answers whatever is owed: the latest
// replan if there is one not yet answered, else plan 1. So newer requests supersede older ones
// (a run made obsolete is cancelled), and a restarted planner, which gets both durable samples
// again, answers the latest replan exactly as before (same plan_id, seed, cells).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "hexnav/common/param_table.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/ros2.hpp"
#include "hexnav/mission_planner/adapter/answer.hpp"
#include "hexnav/mission_planner/adapter/mission.hpp"

namespace hexnav::planner::adapter {

enum class LogLevel : std::uint8_t { info, error };
using LogFn = std::function<void(LogLevel, const std::string&)>;
// Logs LINE through hexnav_log (spdlog; hexnav/log/log.hpp) as logger "hexnav-mission-planner",
// at info or error: a timestamp and the level on a terminal or in a file, the syslog priority
// under systemd.
void log_to_spdlog(LogLevel level, const std::string& line);

struct PlannerServiceOptions {
  dds_domainid_t domain_id = 0;  // the participant's domain (a Domain on it, if any, must outlive the service)
  std::uint32_t planner_id = 1;  // PlannerStatus key
  double status_period_s = 1.0;  // PlannerStatus also goes out on every change
  // Vehicles served at once: one slot each, taken by a vehicle's first mission or replan request
  // and freed when its mission_request instance is disposed, unregistered or has no writers.
  // A request that would need a slot beyond this is rejected naming the limit.
  int max_vehicles = 64;
  // The Mission::replan_deadline_ms of every accepted mission whose request leaves its own
  // replan_deadline_ms 0: an ICACO replan answers the best path found by then, with its gap to
  // the exact optimum. 0: no deadline.
  double replan_deadline_ms = kDefaultReplanDeadlineMs;
  // Every accepted mission's Mission::max_gap_pct (what flies: ICACO's plan or the exact path).
  double max_gap_pct = kDefaultMaxGapPct;
  bool quiet = false;            // drop info lines (requests, answers); errors are always logged
  // Also publish PlannerStatus under ROS 2's conventions: topic rt/hexnav/planner_status, keyless
  // type hexnav_msgs::msg::dds_::PlannerStatus_ (docs/dds.md#ros-2-names).
  bool ros2_names = false;
  LogFn log = log_to_spdlog;     // one line per call; called from the service's threads
  // hexnav-mission-planner's --exit-after: wall seconds until it stops (0: until SIGINT or
  // SIGTERM). The service itself does not read it; its main does.
  double exit_after_s = 0.0;

  // Ok when usable, else an Error at the bad field and why (planner_service_params()).
  Result<void> validate() const;
};

// The service's parameter table (common/param_table.hpp): validate(), hexnav-mission-planner's
// options and their ranges, the docs/mission-planner.md#hexnav-mission-planner table.
const params::Table<PlannerServiceOptions>& planner_service_params();

// What PlannerStatus reports, for the service's owner (the same numbers).
struct PlannerCounters {
  std::uint64_t missions = 0;  // mission requests accepted
  std::uint64_t replans = 0;   // replan requests answered (a path or PLAN_NO_PATH)
  std::uint64_t rejected = 0;  // requests rejected (bad fields, not the current mission)
  std::uint64_t no_path = 0;   // sound requests with no path (missions and replans)
  std::uint64_t answers = 0;   // GlobalPath samples written
  std::uint64_t cancelled = 0; // runs stopped because a newer request superseded them
  std::uint64_t full = 0;      // requests rejected because max_vehicles slots were taken (also in rejected)
  std::uint64_t freed = 0;     // slots freed (the vehicle's mission disposed or its writer gone)
  std::uint64_t slots = 0;     // vehicles with state now
  std::string last_error;
  std::string last_flown;      // whose path the latest answer with a path flies, and why (GlobalPath.flown, flown_why)
  std::string last_flown_why;
};

class PlannerService {
 public:
  // Creates the participant, readers and writers and starts both threads. Throws
  // std::invalid_argument for bad options, hexnav::dds::DdsError when DDS set-up fails.
  explicit PlannerService(PlannerServiceOptions options);
  ~PlannerService();  // stop()
  PlannerService(const PlannerService&) = delete;
  PlannerService& operator=(const PlannerService&) = delete;

  // Stops both threads (a run in progress is cancelled and not answered) and returns when they
  // have joined. Idempotent. Entities are deleted with the service.
  void stop();

  PlannerCounters counters() const;

 private:
  struct PendingReplan;
  struct Slot;
  struct Running {
    bool active = false;
    std::uint32_t vehicle_id = 0;
    std::uint64_t mission_id = 0;
    std::uint32_t plan_id = 0;
  };

  void dds_loop();
  void worker_loop();
  // DDS thread, lock held:
  void on_mission(std::unique_ptr<hexnav::dds::Sample<hexnav_msg_MissionRequest>> sample);
  void on_replan(const hexnav_msg_ReplanRequest& r);
  // The mission_request instance of vehicle_id was disposed or lost its writers: drop its state.
  void on_mission_gone(std::uint32_t vehicle_id, dds_instance_state_t state);
  // The vehicle's slot, a new one when there is room; nullptr when max_vehicles are taken.
  std::shared_ptr<PlannerService::Slot> slot_for(std::uint32_t vehicle_id);
  std::string full_error(const std::string& who) const;
  void enqueue(std::uint32_t vehicle_id);
  void cancel_running_if(std::uint32_t vehicle_id, std::uint64_t mission_id, std::uint32_t below_plan_id);
  // Lock held:
  void publish(const Answer& a, const Mission* mission);
  void publish_status();
  // Counts and logs a rejected request; answered_plan_id: the PLAN_REJECTED GlobalPath written for it.
  void reject(const std::string& error, std::optional<std::uint32_t> answered_plan_id = std::nullopt);
  void info(const std::string& line) const;

  PlannerServiceOptions options_;
  hexnav::dds::Participant participant_;
  // Secured: whom each replan writer speaks for, filled by replan_reader_'s listener as writers
  // match (declared before the reader: outlives it).
  hexnav::dds::WriterPartitions replan_writers_;
  hexnav::dds::Topic<hexnav_msg_MissionRequest> mission_topic_;
  hexnav::dds::Topic<hexnav_msg_ReplanRequest> replan_topic_;
  hexnav::dds::Topic<hexnav_msg_GlobalPath> path_topic_;
  hexnav::dds::Topic<hexnav_msg_PlannerStatus> status_topic_;
  hexnav::dds::Reader<hexnav_msg_MissionRequest> mission_reader_;
  hexnav::dds::Reader<hexnav_msg_ReplanRequest> replan_reader_;
  hexnav::dds::Writer<hexnav_msg_GlobalPath> path_writer_;
  hexnav::dds::Writer<hexnav_msg_PlannerStatus> status_writer_;
  hexnav::dds::Ros2Mirror<hexnav_msg_PlannerStatus> ros2_status_;  // --ros2-names
  hexnav::dds::GuardCondition stop_guard_;
  hexnav::dds::WaitSet waitset_;

  // Everything below is shared by the two threads, under mutex_.
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;
  bool stopping_ = false;
  std::map<std::uint32_t, std::shared_ptr<Slot>> slots_;  // shared: the worker keeps one across unlocks
  std::deque<std::uint32_t> queue_;  // vehicles with something owed, each at most once
  Running running_;
  std::atomic<bool> cancel_{false};  // polled by the planner of the running job
  PlannerCounters counters_;
  hexnav_msg_PlannerState state_ = hexnav_msg_PLANNER_IDLE;
  hexnav_msg_PlannerState settled_state_ = hexnav_msg_PLANNER_IDLE;  // after the latest answer
  std::uint32_t status_vehicle_ = 0;
  std::uint64_t status_mission_ = 0;
  std::uint32_t status_plan_id_ = 0;
  double last_runtime_ms_ = 0.0;
  hexnav::dds::Sample<hexnav_msg_GlobalPath> path_sample_;  // reused: its sequences keep their room

  std::mutex stop_mutex_;  // serialises stop() callers
  std::thread dds_thread_;
  std::thread worker_thread_;
};

}  // namespace hexnav::planner::adapter
