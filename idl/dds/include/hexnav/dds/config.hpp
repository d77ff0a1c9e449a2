#pragma once

#include <optional>
#include <string>

#include "hexnav/dds/entity.hpp"

namespace hexnav::dds {

// A loopback-only Cyclone configuration (docs/platform.md): interface lo, no multicast,
// unicast discovery to 127.0.0.1 with automatic participant indices.
std::string loopback_config_xml(int max_participants = 32);

// Opens the DDS domain a service runs in. With CYCLONEDDS_URI set, Cyclone reads it and this
// returns nothing (participants on `id` use that config). Without it, the domain is created
// in-process from loopback_config_xml(): hexnav never falls back to Cyclone's default of
// multicast on every interface. Keep the returned Domain alive as long as its participants.
std::optional<Domain> open_domain(dds_domainid_t id);

// "loopback (built in)" or the URI in use, for start-up banners.
std::string config_description();

}  // namespace hexnav::dds
