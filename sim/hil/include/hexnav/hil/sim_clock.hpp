#pragma once

// The clock's DDS side (docs/hil-sim.md#roles): writes SimClock, one sample per tick while running
// and one SIM_FINISHED at the end. Which tick and when is the clock loop's business (clock.hpp);
// this only says it on the wire. Called from the mission's one thread only.

#include <cstdint>
#include <vector>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/hil/options.hpp"
#include "hexnav/hil/topics.hpp"

namespace hexnav::hil {

// What a SimClock sample announces besides the tick: what was written before it.
struct TickNews {
  std::uint64_t state_seq = 0;          // the VehicleState of this tick (0: withheld)
  std::uint64_t threat_generation = 0;  // the newest ThreatReport written
  std::uint32_t plan_id = 0;            // the newest GlobalPath of this mission seen
  // A lockstep fleet: the other vehicles in the sky and their states of this tick (none: alone).
  const std::vector<hexnav_msg_SkyVehicle>* sky = nullptr;
};

class SimClockWriter {
 public:
  // Uses the options' vehicle_id, mission_id, mode and speed; period_s: the control period.
  // partition: the writer's (empty: the default one; a fleet's: dds::fleet_clock_partition).
  SimClockWriter(const SimTopics& topics, const SimOptions& options, double period_s, const std::string& partition = {});

  // DDS has matched the writer with a reader (a tick written before would be lost).
  bool connected() const { return clocks_.matched() >= 1; }
  int readers() const { return clocks_.matched(); }
  // Tick k at mission time t, SIM_RUNNING; counted in ticks().
  void running(long k, double t, const TickNews& news);
  // SIM_FINISHED, tick = ticks(), t = ticks() x period.
  void finished(const TickNews& news);
  // Lockstep: the last sample again, unchanged (the tick's hand-over: its answer is overdue).
  void resend();
  long resends() const { return resends_; }
  long ticks() const { return ticks_; }
  void wait_for_acks(dds_duration_t timeout) const;
  // Bytes the clock writer sent again on readers' NACKs (Cyclone's statistic; -1: unknown).
  long long rexmit_bytes() const { return clocks_.rexmit_bytes(); }

 private:
  void write(long k, double t, hexnav_msg_SimState state, const TickNews& news);

  const SimOptions& o_;
  double period_s_;
  dds::Writer<hexnav_msg_SimClock> clocks_;
  long ticks_ = 0;
  long resends_ = 0;
  std::vector<hexnav_msg_SkyVehicle> sky_;  // what the last sample's sky points at
  hexnav_msg_SimClock last_{};
};

}  // namespace hexnav::hil
