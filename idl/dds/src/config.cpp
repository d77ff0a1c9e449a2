#include "hexnav/dds/config.hpp"

#include <cstdlib>

namespace hexnav::dds {

std::string reliability_timing_xml() {
  // docs/dds.md#reliability-under-packet-loss says why each value; deploy/cyclonedds-loopback.xml
  // has the same (dds_layer_tests checks).
  return "<Internal><HeartbeatInterval min=\"500 us\" minsched=\"500 us\" max=\"100 ms\">500 us</HeartbeatInterval>"
         "<NackDelay>500 us</NackDelay><AutoReschedNackDelay>100 ms</AutoReschedNackDelay></Internal>";
}

namespace {

Result<void> check_loss(int loss_permille) {
  if (loss_permille < 0 || loss_permille > 1000)
    return Error{"packet loss", std::to_string(loss_permille) + " per mille is outside [0, 1000]", ErrorKind::out_of_range};
  return {};
}

std::string config_xml(int max_participants, int loss_permille) {
  std::string timing = reliability_timing_xml();
  if (loss_permille > 0) {
    const std::string close = "</Internal>";
    timing.insert(timing.size() - close.size(), "<Test><XmitLossiness>" + std::to_string(loss_permille) + "</XmitLossiness></Test>");
  }
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" +
         std::to_string(max_participants) +
         "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>" + timing + "</Domain></CycloneDDS>";
}

}  // namespace

std::string loopback_config_xml(int max_participants) { return config_xml(max_participants, 0); }

Result<std::string> lossy_loopback_config_xml(int max_participants, int loss_permille) {
  if (Result<void> ok = check_loss(loss_permille); !ok.ok()) return ok.error();
  return config_xml(max_participants, loss_permille);
}

Result<std::string> loss_fragment_xml(int loss_permille) {
  if (Result<void> ok = check_loss(loss_permille); !ok.ok()) return ok.error();
  return "<CycloneDDS><Domain Id=\"any\"><Internal><Test><XmitLossiness>" + std::to_string(loss_permille) +
         "</XmitLossiness></Test></Internal></Domain></CycloneDDS>";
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
