#include "hexnav/hil/sensors.hpp"

#include <cmath>

#include "hexnav/dds/mission.hpp"

namespace hexnav::hil {

using namespace hexnav::dds;

Sensors::Sensors(const SimTopics& t, std::uint32_t source_id)
// Secured, in the source's partition src<source_id> (docs/security.md#vehicles-are-separated).
    : threats_(t.participant, t.threat, profile::threat_report(), source_partition(source_id)), source_id_(source_id) {}

void Sensors::sense(flight::FlightRecorder& recorder, double t, Vec2 vehicle_m) {
  recorder.popups_due(t, vehicle_m, [&](int i, const Popup& p) { report(i, p, t); });
}

void Sensors::report(int id, const Popup& p, double t) {
  hexnav_msg_ThreatReport r{};
  r.source_id = source_id_;
  r.threat_id = id;
  r.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  set_bounded(r.name, p.name);
  r.center_m = {p.center_m.x, p.center_m.y};
  r.radius_m = p.radius_m;
  r.generation = ++generation_;
  threats_.write(r);
  reported_.push_back(id);
}

void Sensors::dispose_all() {
  for (int id : reported_) {
    hexnav_msg_ThreatReport key{};
    key.source_id = source_id_;
    key.threat_id = id;
    threats_.dispose(key);
  }
}

void Sensors::wait_for_acks(dds_duration_t timeout) const { dds_wait_for_acks(threats_.handle(), timeout); }

}  // namespace hexnav::hil
