#pragma once

#include <dds/dds.h>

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
Qos velocity_command();
Qos executive_status();
Qos planner_status();
Qos sim_clock();
// The lease a planner offers on planner_status: readers see it die within this (AUTOMATIC).
inline constexpr dds_duration_t kPlannerLease = DDS_SECS(2);
}  // namespace profile

}  // namespace hexnav::dds
