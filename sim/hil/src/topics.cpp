#include "hexnav/hil/topics.hpp"

namespace hexnav::hil {

using namespace hexnav::dds;

SimTopics::SimTopics(dds_domainid_t domain)
    : participant(domain),
      mission(participant, profile::mission_request()),
      path(participant, profile::global_path()),
      request(participant, profile::replan_request()),
      threat(participant, profile::threat_report()),
      state(participant, profile::vehicle_state()),
      command(participant, profile::velocity_command()),
      clock(participant, profile::sim_clock()),
      status(participant, profile::executive_status()) {}

}  // namespace hexnav::hil
