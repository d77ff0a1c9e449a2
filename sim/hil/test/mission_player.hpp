#pragma once

// The mission planner and a lockstep executive in one test participant, for sim_dds_test.cpp: the
// executive core stepping once per SimClock tick on the state and threats the clock announced,
// the planner answering with flight::exact_planner / replan_around as hexnav fly does. Every
// sample it sees is recorded; the test reads the histories after finish().

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/executive/executive.hpp"

namespace hexnav::hil::test {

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
        mission_topic_(p_, dds::profile::mission_request()),
        path_topic_(p_, dds::profile::global_path()),
        request_topic_(p_, dds::profile::replan_request()),
        threat_topic_(p_, dds::profile::threat_report()),
        state_topic_(p_, dds::profile::vehicle_state()),
        command_topic_(p_, dds::profile::velocity_command()),
        clock_topic_(p_, dds::profile::sim_clock()),
        status_topic_(p_, dds::profile::executive_status()),
        missions_(p_, mission_topic_, dds::profile::mission_request()),
        threats_(p_, threat_topic_, dds::profile::threat_report()),
        states_(p_, state_topic_, dds::profile::vehicle_state()),
        clocks_(p_, clock_topic_, dds::profile::sim_clock()),
        paths_(p_, path_topic_, dds::profile::global_path()),
        requests_(p_, request_topic_, dds::profile::replan_request()),
        // Offers a deadline (1 ms) a real-time vehicle's reader accepts at any speed (RxO).
        commands_(p_, command_topic_, dds::profile::velocity_command(DDS_MSECS(1))),
        status_(p_, status_topic_, dds::profile::executive_status()),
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
  int repeated_clocks = 0;  // ticks the simulator sent again (not new ticks)
  int repeated_states = 0;
  int threat_reports = 0;
  int threat_disposals = 0;
  bool clock_ran_ahead = false;  // a tick came while the previous one's command was held back
  bool clock_ran_ahead_of_plan = false;  // a tick came while a replan answer was held back
  double held_us = 0.0;          // how long the held-back command was held (steady clock)
  int replans_held = 0;          // replan answers held back
  std::string mission_source;
  std::string mission_name;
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
  dds::Participant p_;
  dds::Topic<hexnav_msg_MissionRequest> mission_topic_;
  dds::Topic<hexnav_msg_GlobalPath> path_topic_;
  dds::Topic<hexnav_msg_ReplanRequest> request_topic_;
  dds::Topic<hexnav_msg_ThreatReport> threat_topic_;
  dds::Topic<hexnav_msg_VehicleState> state_topic_;
  dds::Topic<hexnav_msg_VelocityCommand> command_topic_;
  dds::Topic<hexnav_msg_SimClock> clock_topic_;
  dds::Topic<hexnav_msg_ExecutiveStatus> status_topic_;
  dds::Reader<hexnav_msg_MissionRequest> missions_;
  dds::Reader<hexnav_msg_ThreatReport> threats_;
  dds::Reader<hexnav_msg_VehicleState> states_;
  dds::Reader<hexnav_msg_SimClock> clocks_;
  dds::Writer<hexnav_msg_GlobalPath> paths_;
  dds::Writer<hexnav_msg_ReplanRequest> requests_;
  dds::Writer<hexnav_msg_VelocityCommand> commands_;
  dds::Writer<hexnav_msg_ExecutiveStatus> status_;
  dds::WaitSet ws_;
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
  std::optional<hexnav_msg_VelocityCommand> last_command_;  // the last answer written
};

}  // namespace hexnav::hil::test
