#pragma once

#include <dds/dds.h>

#include <string>
#include <vector>

namespace hexnav::dds {

// Owns a dds_qos_t. Setters chain: Qos().reliable().transient_local().keep_last(1).
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& o);
  Qos& operator=(const Qos& o);
  Qos(Qos&& o) noexcept;
  Qos& operator=(Qos&& o) noexcept;

  Qos& reliable(dds_duration_t max_blocking = DDS_MSECS(100));
  Qos& best_effort();
  Qos& volatile_durability();
  Qos& transient_local();
  Qos& keep_last(int depth);
  Qos& keep_all();
  Qos& deadline(dds_duration_t period);
  Qos& liveliness_automatic(dds_duration_t lease);
  // What a TRANSIENT_LOCAL writer keeps for late joiners (docs/platform.md: default last 1).
  Qos& durability_history(int depth);
  // Whether deleting a writer disposes its instances (Cyclone's default: yes). A writer-only
  // policy: readers ignore it and matching does not depend on it.
  Qos& autodispose(bool on);
  // The PARTITION policy: the one partition `name` (a publisher's or subscriber's policy; the
  // Writer and Reader constructors taking a partition set it on their own publisher/subscriber).
  Qos& partition(const char* name);
  // ... every one of `names` ("" is the default partition).
  Qos& partitions(const std::vector<std::string>& names);

  const dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

// The QoS of every hexnav topic, one function per topic, used by writers and readers alike so
// they always match (docs/dds.md#topics lists them with the reasons).
namespace profile {
Qos mission_request();
Qos global_path();
Qos replan_request();
Qos threat_report();
Qos vehicle_state();
// deadline: what the executive's writer offers and the vehicle's reader requests (wall time;
// docs/dds.md#topics, "Command deadline"); a reader matches a writer offering at most its own.
// DDS_INFINITY: none (a reader requesting none matches every writer).
Qos velocity_command(dds_duration_t deadline = DDS_INFINITY);
Qos executive_status();  // the executive's writer offers kExecutiveLease
Qos planner_status();
Qos sim_clock();
// A lockstep reader of a stream (vehicle_state, sim_clock, velocity_command): the topic's QoS,
// best effort. It matches the topic's reliable writers (RxO), receives what arrives at once, in
// order, and is never held back behind a lost sample waiting for Cyclone's repair: lockstep's
// own hand-over, keyed by tick, sends a tick's samples again until it is answered
// (docs/dds.md#lockstep).
Qos lockstep_reader(Qos stream);
Qos flight_command();
// The lease a planner offers on planner_status: readers see it die within this (AUTOMATIC).
inline constexpr dds_duration_t kPlannerLease = DDS_SECS(2);
// The lease the executive offers on executive_status (AUTOMATIC): a crash shows within it.
inline constexpr dds_duration_t kExecutiveLease = DDS_SECS(1);
// The default command deadline: 3 control periods of 0.1 s (simulated; wall = this / speed).
// hexnav-executive's offer and hexnav-sim's request (their --command-deadline) both default to
// it and take [kMinCommandDeadlineSimS, kMaxCommandDeadlineSimS] (their parameter tables).
inline constexpr double kCommandDeadlineSimS = 0.3;
inline constexpr double kMinCommandDeadlineSimS = 0.01;
inline constexpr double kMaxCommandDeadlineSimS = 3600.0;
// The speeds (simulated seconds per wall second) real time runs at: hexnav-executive's,
// hexnav-sim's and hexnav mission's --speed take [kMinSpeed, kMaxSpeed].
inline constexpr double kMinSpeed = 1e-3;
inline constexpr double kMaxSpeed = 1000.0;
// A deadline of sim_s simulated seconds at `speed` simulated seconds per wall second, in wall
// ns: the one conversion both ends use, so equal settings always match.
inline dds_duration_t command_deadline(double sim_s, double speed) {
  return static_cast<dds_duration_t>(sim_s / speed * 1e9);
}
}  // namespace profile

}  // namespace hexnav::dds
