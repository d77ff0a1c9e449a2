#include "hexnav/dds/config.hpp"

#include <cstdlib>

namespace hexnav::dds {

std::string loopback_config_xml(int max_participants) {
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" +
         std::to_string(max_participants) +
         "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
}

namespace {
bool uri_set() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && *uri != '\0';
}
}  // namespace

std::optional<Domain> open_domain(dds_domainid_t id) {
  if (uri_set()) return std::nullopt;
  return Domain(id, loopback_config_xml());
}

std::string config_description() {
  if (uri_set()) return std::getenv("CYCLONEDDS_URI");
  return "loopback (built in; CYCLONEDDS_URI is not set)";
}

}  // namespace hexnav::dds
