#pragma once

// The sensors (docs/hil-sim.md#roles): the scenario's pop-ups, as the FlightRecorder's
// PopupSchedule makes them appear (the same schedule as hexnav fly's, deferral included), written
// as ThreatReports; every threat written is disposed at the end of the mission. Called from the
// mission's one thread only.

#include <cstdint>
#include <vector>

#include "hexnav/common/scenario.hpp"
#include "hexnav/dds/endpoint.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/hil/topics.hpp"

namespace hexnav::hil {

class Sensors {
 public:
  // source_id (> 0) is every report's ThreatReport.source_id: the key is (source_id, threat_id).
  Sensors(const SimTopics& topics, std::uint32_t source_id);

  // The pop-ups appearing at t with the vehicle at vehicle_m (into the recorder's truth field),
  // each written as a ThreatReport.
  void sense(flight::FlightRecorder& recorder, double t, Vec2 vehicle_m);
  // Writes one: source_id, threat_id = index in the scenario's popups:, stamp t, generation 1, 2, ...
  void report(int id, const Popup& popup, double t);

  // The generation of the last report written (SimClock.threat_generation); 0 before any.
  std::uint64_t generation() const { return generation_; }
  long reports() const { return static_cast<long>(reported_.size()); }

  // Disposes every threat instance written (the threats are gone with the mission).
  void dispose_all();
  // Waits up to timeout for reliable readers to acknowledge what was written.
  void wait_for_acks(dds_duration_t timeout) const;

 private:
  dds::Writer<hexnav_msg_ThreatReport> threats_;
  std::uint32_t source_id_;
  std::uint64_t generation_ = 0;
  std::vector<int> reported_;  // threat ids written
};

}  // namespace hexnav::hil
