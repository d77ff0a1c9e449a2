#pragma once

// The executive service's supervisor (docs/executive.md#threads): the non-real-time side of the
// loop. It builds missions from MissionRequest samples (parsing, map, config, Executive: all
// allocating) and posts them to the loop, frees what the loop gives back, and turns what the
// loop reported (its event ring, its telemetry counters) into log lines through spdlog, rate
// limited. Plain samples in (the service's supervisor thread takes them from the reader), log
// lines out: no DDS entity here, so it is tested without a domain.

#include <cstdint>
#include <limits>
#include <memory>
#include <spdlog/logger.h>
#include <string>

#include "hexnav/common/result.hpp"
#include "hexnav/executive/adapter/loop_events.hpp"
#include "hexnav/executive/adapter/mission.hpp"
#include "hexnav/executive/adapter/telemetry.hpp"
#include "mission_request.h"

namespace hexnav::executive::adapter {

// A MissionRequest into a Mission ready for the loop: the scenario parsed
// (dds::scenario_from_request), its `uav:` overrides applied, popup_capacity kMaxThreats (every
// pop-up a ReplanRequest can carry, whatever the scenario), validated, the Executive built.
// Errors name the request and the field or line. Allocates; may not be called on the loop.
Result<std::unique_ptr<Mission>> build_mission(const hexnav_msg_MissionRequest& m);
// "mission 7 accepted (open-12: 12x12 hex, 1000 m, 0 uav overrides, control period 0.1 s)"
std::string describe_accepted(const hexnav_msg_MissionRequest& m, const Mission& mission, const Scenario& scenario);

class Supervisor {
 public:
  // At most this many lines a second (then one "N log lines suppressed").
  static constexpr int kLinesPerSecond = 20;

  // log: where the lines go (nullptr: nowhere). The channel and ring outlive the supervisor.
  Supervisor(std::uint32_t vehicle_id, MissionChannel& channel, EventRing& events, std::shared_ptr<spdlog::logger> log);

  // A MissionRequest as taken from the reader (valid false: a disposal, which changes nothing;
  // the current mission flies on). Another vehicle's and a mission id seen last are ignored. A
  // new one is built and posted (true), or rejected: counted, its error handed to the loop for
  // last_error and logged (false).
  bool offer(const hexnav_msg_MissionRequest& m, bool valid);
  // Frees what the loop gave back (a replaced mission, a consumed rejection note).
  void collect();
  // Logs what the loop reported since the last call: every event in the ring, then, from the
  // telemetry, rejections (counter deltas, one line per kind per second with that kind's last
  // error), overruns, failed writes and dropped events. now_ns: CLOCK_MONOTONIC.
  void log(const Telemetry& t, std::int64_t now_ns);

 private:
  void line(spdlog::level::level_enum level, const std::string& s);  // rate limited
  void say(spdlog::level::level_enum level, const std::string& s);   // not rate limited

  std::uint32_t vehicle_id_;
  MissionChannel& channel_;
  EventRing& events_;
  std::shared_ptr<spdlog::logger> log_;
  bool mission_seen_ = false;
  std::uint64_t last_mission_seen_ = 0;
  Telemetry logged_;  // the counters as last logged
  static constexpr std::int64_t kLongAgo = std::numeric_limits<std::int64_t>::min() / 2;
  std::int64_t window_start_ns_ = kLongAgo;
  int lines_in_window_ = 0;
  std::uint64_t suppressed_ = 0;
  std::int64_t last_rejection_log_ns_[3] = {kLongAgo, kLongAgo, kLongAgo};
};

}  // namespace hexnav::executive::adapter
