#pragma once

// hexnav-bridge's DDS side (docs/bridge.md): a read-only participant (TopicTap) whose samples
// become the Hub's channels: every hexnav topic as its raw CDR (omgidl schema), and the flight as
// Foxglove's well-known schemas (scene, poses, trails) plus hexnav's flight status for the page;
// optionally every sample recorded into an MCAP file as `hexnav mission --record` does. One
// thread takes from DDS and publishes; it never waits for a WebSocket client (the Hub's queues
// are bounded and drop their oldest).
#include <atomic>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "hexnav/bridge/hub.hpp"
#include "hexnav/bridge/recorder.hpp"
#include "hexnav/bridge/tap.hpp"
#include "hexnav/common/result.hpp"
#include "hexnav/common/scenario.hpp"
#include "hexnav/dds/entity.hpp"

namespace hexnav::bridge {

struct BridgeOptions {
  int domain = 0;
  std::string record;    // MCAP file ("" none)
  std::string scenario;  // a scenario file for the map when MissionRequest may not be read ("" none)
  std::size_t trail_points = 600;   // per vehicle (60 s at 10 Hz)
  int trail_every = 10;             // states between trail updates
};

struct BridgeCounters {
  std::uint64_t samples = 0;  // handled: their messages are published once this counts them
  std::uint64_t recorded = 0;
  // Samples not drawn (NaN or inf positions, a non-positive radius, a MissionRequest that does
  // not validate); their raw CDR is still forwarded and recorded as it came.
  std::uint64_t rejected = 0;
  std::string last_error;  // the latest rejection: topic, key and field
};

class BridgeService {
 public:
  // Opens the recording and the scenario file, then DDS (the process's credentials,
  // dds::use_credentials), and starts the DDS thread: the running service, or an Error naming
  // what failed (the recording's or the scenario's file; the domain when DDS refuses).
  static Result<std::unique_ptr<BridgeService>> open(const BridgeOptions& o);
  ~BridgeService();
  BridgeService(const BridgeService&) = delete;
  BridgeService& operator=(const BridgeService&) = delete;
  Hub& hub() { return *hub_; }
  const std::vector<std::string>& skipped() const { return tap_->skipped(); }
  BridgeCounters counters() const;
  // Stops the DDS thread and closes the recording: ok, or the recording's Error.
  Result<void> stop();
  // Handles one sample as the DDS thread does with what its tap takes. For tests of what a sample
  // DDS seldom delivers does (a valid sample of an already disposed instance); call it only while
  // no sample is flowing on the domain (the DDS thread then calls nothing).
  void offer(const TapSample& s) { on_sample(s); }

 private:
  // What open() has opened already; the DDS entities it makes throw DdsError, which open() takes.
  BridgeService(const BridgeOptions& o, std::optional<mcap::TopicRecording> recording, const Scenario* scenario);
  void run();
  void on_sample(const TapSample& s);
  void handle(const TapSample& s);
  void set_map(const Scenario& sc, std::int64_t t_ns);

  BridgeOptions o_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<TopicTap> tap_;
  std::unique_ptr<Hub> hub_;
  std::optional<mcap::TopicRecording> recording_;
  MissionClock clock_;
  StateRepeats repeats_;  // lockstep resends: one state drawn and recorded once
  std::map<std::string, std::uint32_t> raw_channel_;
  std::uint32_t ch_map_ = 0, ch_threats_ = 0, ch_paths_ = 0, ch_trails_ = 0, ch_tf_ = 0, ch_flight_ = 0, ch_location_ = 0;
  std::optional<GeoFrame> geo_;  // the map on the Earth, when the mission has an origin
  std::optional<std::string> map_from_;  // what the map came from
  struct VehicleView {
    std::deque<Vec2> trail;
    int states = 0;
    std::int64_t t_ns = 0;
    Vec2 pos;
    int mode = 0;
    std::uint32_t plan_id = 0;
    int subpath = 0;
    int key_nodes = 0;
    double clearance_m = -1;
    int sim_state = 0;
  };
  std::map<std::uint32_t, VehicleView> vehicles_;
  void publish_flight(std::uint32_t vehicle);
  void reject(std::string why);
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex counters_m_;
  BridgeCounters counters_;
  std::optional<Error> record_error_;
};

}  // namespace hexnav::bridge
