#pragma once

#include <optional>
#include <string>

#include "hexnav/common/result.hpp"
#include "hexnav/dds/entity.hpp"

namespace hexnav::dds {

// The reliable protocol's timing in every hexnav config, a fragment of <Domain>: Cyclone's
// Internal/HeartbeatInterval, NackDelay and AutoReschedNackDelay set so that a lost packet is
// repaired within about a millisecond instead of Cyclone's default 100 ms heartbeat
// (docs/dds.md#reliability-under-packet-loss). deploy/cyclonedds-loopback.xml carries the same.
std::string reliability_timing_xml();

// A loopback-only Cyclone configuration (docs/platform.md): interface lo, no multicast,
// unicast discovery to 127.0.0.1 with automatic participant indices, and
// reliability_timing_xml().
std::string loopback_config_xml(int max_participants = 32);
// The same with Cyclone's Internal/Test/XmitLossiness when loss_permille > 0: every
// participant of the domain drops that many per mille of its outgoing packets (tests and
// benchmarks only; `hexnav mission --loss`). An out_of_range Error outside [0, 1000].
Result<std::string> lossy_loopback_config_xml(int max_participants, int loss_permille);

// Cyclone's Internal/Test/XmitLossiness alone, as a configuration fragment to follow a user's
// CYCLONEDDS_URI after a comma (Cyclone reads the list in order, a later source's settings over
// an earlier one's): every participant of the domain drops that many per mille of the packets it
// sends, whatever else the user's config says (`hexnav mission --loss`). An out_of_range Error
// outside [0, 1000].
Result<std::string> loss_fragment_xml(int loss_permille);

// Opens the DDS domain a service runs in. With CYCLONEDDS_URI set, Cyclone reads it and this
// returns nothing (participants on `id` use that config). Without it, the domain is created
// in-process from loopback_config_xml(): hexnav never falls back to Cyclone's default of
// multicast on every interface. Keep the returned Domain alive as long as its participants.
std::optional<Domain> open_domain(dds_domainid_t id);

// "loopback (built in)" or the URI in use, for start-up banners.
std::string config_description();

}  // namespace hexnav::dds
