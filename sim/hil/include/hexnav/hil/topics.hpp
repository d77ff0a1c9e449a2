#pragma once

// The simulator's DDS participant and the eight topics of a mission (docs/dds.md#topics). The
// roles (ground station, vehicle, sensors, clock writer) each create their own readers and writers
// on these; the mission (mission.hpp) owns one SimTopics and outlives the roles built on it.

#include "hexnav/dds/endpoint.hpp"

namespace hexnav::hil {

struct SimTopics {
  explicit SimTopics(dds_domainid_t domain);

  dds::Participant participant;
  dds::Topic<hexnav_msg_MissionRequest> mission;
  dds::Topic<hexnav_msg_GlobalPath> path;
  dds::Topic<hexnav_msg_ReplanRequest> request;
  dds::Topic<hexnav_msg_ThreatReport> threat;
  dds::Topic<hexnav_msg_VehicleState> state;
  dds::Topic<hexnav_msg_VelocityCommand> command;
  dds::Topic<hexnav_msg_SimClock> clock;
  dds::Topic<hexnav_msg_ExecutiveStatus> status;
};

}  // namespace hexnav::hil
