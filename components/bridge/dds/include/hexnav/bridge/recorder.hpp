#pragma once

// Recording DDS samples into an MCAP file (docs/recording.md): what `hexnav mission --record`
// and `hexnav-bridge --record` write. Every valid sample a TopicTap takes becomes one message
// of its topic's channel, its CDR as received; not-alive notices are not messages (MCAP has no
// dispose: a replay sees a threat's end in the SimClock's SIM_FINISHED, docs/recording.md).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "hexnav/bridge/tap.hpp"
#include <map>

#include "hexnav/common/result.hpp"
#include "hexnav/dds/entity.hpp"
#include "hexnav/mcap/topic_recording.hpp"

namespace hexnav::bridge {

// Mission time for samples that carry none: the newest SimClock or VehicleState stamp seen.
class MissionClock {
 public:
  // The sample's log time (ns): its own stamp for vehicle_state and sim_clock, else the newest
  // such stamp seen so far (0 before the clock runs). Never negative.
  std::uint64_t log_time(const TapSample& s);

 private:
  std::int64_t now_ns_ = 0;
};

// Lockstep's hand-over writes a tick's VehicleState again until the tick is answered
// (docs/dds.md#lockstep): the same sample, same vehicle and seq. It is one state, recorded and
// drawn once: repeat() is true for a VehicleState whose seq is its vehicle's last one.
class StateRepeats {
 public:
  bool repeat(const TapSample& s);
  std::uint64_t count() const { return count_; }

 private:
  std::map<std::uint32_t, std::uint64_t> last_seq_;  // by vehicle_id
  std::uint64_t count_ = 0;
};

// The writer's source timestamp when DDS gave one, else the log time.
std::uint64_t publish_time(const TapSample& s, std::uint64_t log_time_ns);

// A participant of its own on `domain` (secured with `credentials` when given: the observer
// role), a TopicTap on every hexnav topic it may read, and a thread recording what it takes.
class MissionRecorder {
 public:
  static Result<std::unique_ptr<MissionRecorder>> start(dds_domainid_t domain, const std::filesystem::path& path,
                                                        const dds::Credentials* credentials);
  ~MissionRecorder();
  // Stops once the simulator's SIM_FINISHED clock was recorded (or after `drain_s` wall seconds
  // more, whichever is first), then writes the summary and closes the file.
  Result<bool> finish(double drain_s);

  std::uint64_t messages() const { return messages_.load(); }
  const std::vector<std::string>& skipped() const { return tap_->skipped(); }

 private:
  MissionRecorder() = default;
  void run();
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<TopicTap> tap_;
  std::optional<mcap::TopicRecording> recording_;
  MissionClock clock_;
  StateRepeats repeats_;  // lockstep resends: one state recorded once
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_seen_{false};
  std::atomic<std::uint64_t> messages_{0};
};

}  // namespace hexnav::bridge
