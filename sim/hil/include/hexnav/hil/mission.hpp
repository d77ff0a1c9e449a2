#pragma once

// One mission of the simulator (docs/hil-sim.md): the wiring over the four roles and the record.
//   GroundStation   MissionRequest out; GlobalPath, ReplanRequest, ExecutiveStatus in
//   Vehicle         VelocityCommand in -> VehicleModel -> VehicleState out
//   Sensors         pop-ups (the recorder's PopupSchedule) as ThreatReport, disposed at the end
//   SimClockWriter  SimClock out; the clocks that pace it are clock.hpp's
//   FlightLoop      the one flight loop of one vehicle, with its truth record (sim/flight)
// Start-up (send the mission, wait for the initial plan and for the executive), the clock, the
// end (disposals, SIM_FINISHED, acknowledgements) and the outcome. Everything runs on the
// caller's thread; run() once.

#include <atomic>
#include <optional>
#include <string>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/flight/loop.hpp"
#include "hexnav/flight/recorder.hpp"
#include "hexnav/hil/clock.hpp"
#include "hexnav/hil/ground_station.hpp"
#include "hexnav/hil/progress.hpp"
#include "hexnav/hil/sensors.hpp"
#include "hexnav/hil/sim_clock.hpp"
#include "hexnav/hil/simulator.hpp"
#include "hexnav/hil/topics.hpp"
#include "hexnav/hil/vehicle.hpp"

namespace hexnav::hil {

class Mission final : private ClockedFlight {
 public:
  // Everything passed must outlive the mission; options.mission_id must be set (> 0). Opens the
  // DDS domain when options.open_domain. Throws dds::DdsError when DDS cannot be set up.
  Mission(const SimOptions& options, const Scenario& scenario, const executive::ExecutiveConfig& config,
          const Log& log, const std::atomic<bool>* stop);

  SimOutcome run();

 private:
  // ClockedFlight: what the clocks call (vehicle 0, the only one).
  void take() override;
  void wait_data(std::chrono::nanoseconds max) override;
  void expect_tick(std::size_t, long k) override { vehicle_.expect_tick(k); }
  const std::optional<Command>& tick_command(std::size_t) const override { return vehicle_.tick_command(); }
  const std::optional<Command>& newest_command(std::size_t) const override { return vehicle_.newest_command(); }
  void publish_tick(long k, double t) override;
  void resend_tick() override;
  bool answered(std::size_t, std::uint32_t id) const override { return ground_.answered(id); }
  bool request_seen(std::size_t, std::uint32_t id) const override { return ground_.request(id) != nullptr; }
  void record_replan(std::size_t, std::uint32_t id, double t) override { rec_.replan(ground_.replan_event(id, t, scenario_.map)); }
  bool deadline_missed(std::size_t) override { return vehicle_.deadline_missed(); }

  bool stopped() const { return stop_ != nullptr && stop_->load(); }
  void log(const std::string& line) const {
    progress_.clear();  // a log line never lands after the progress line's text
    if (log_) log_(line);
  }
  // --progress: the terminal line, redrawn from publish_tick.
  void show_progress(double t);
  bool executive_ready() const { return ground_.executive_has_plan() && vehicle_.connected() && clock_.connected(); }
  // Sends the mission, waits for the initial plan and for the executive: exit_code 0 and no
  // error when the flight can start.
  SimOutcome startup();
  void finish_dds();
  DdsStats stats(const ClockRun& run) const;

  const SimOptions& o_;
  const Scenario& scenario_;
  const executive::ExecutiveConfig& config_;
  const Log& log_;
  const std::atomic<bool>* stop_;

  std::optional<dds::Domain> domain_;
  SimTopics topics_;
  GroundStation ground_;
  Vehicle vehicle_;
  flight::FlightLoop loop_;
  flight::FlightRecorder& rec_;  // the loop's one vehicle's
  Sensors sensors_;
  SimClockWriter clock_;
  dds::WaitSet ws_;
  // --progress (progress.hpp): the line, the route's length at take-off, the wall time then.
  mutable ProgressLine progress_;
  double route_m_ = 0.0;
  std::chrono::steady_clock::time_point flying_since_{};
  long resent_requests_ = 0;  // start-up: the mission request written again
};

}  // namespace hexnav::hil
