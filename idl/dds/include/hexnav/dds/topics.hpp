#pragma once

// The generated types (idl/) and their topic names. Include this only from DDS adapters and
// services: algorithm cores never see it (docs/architecture.md).

#include "executive_status.h"
#include "flight_command.h"
#include "global_path.h"
#include "mission_request.h"
#include "planner_status.h"
#include "replan_request.h"
#include "sim_clock.h"
#include "threat_report.h"
#include "vehicle_state.h"
#include "velocity_command.h"

namespace hexnav::dds {

template <class T>
struct TopicTraits;

#define HEXNAV_DDS_TOPIC(Type, topic_name)                                       \
  template <>                                                                    \
  struct TopicTraits<Type> {                                                     \
    static const dds_topic_descriptor_t* descriptor() { return &Type##_desc; }   \
    static constexpr const char* name = topic_name;                              \
  }

HEXNAV_DDS_TOPIC(hexnav_msg_MissionRequest, "hexnav/mission_request");
HEXNAV_DDS_TOPIC(hexnav_msg_GlobalPath, "hexnav/global_path");
HEXNAV_DDS_TOPIC(hexnav_msg_ReplanRequest, "hexnav/replan_request");
HEXNAV_DDS_TOPIC(hexnav_msg_ThreatReport, "hexnav/threat_report");
HEXNAV_DDS_TOPIC(hexnav_msg_VehicleState, "hexnav/vehicle_state");
HEXNAV_DDS_TOPIC(hexnav_msg_VelocityCommand, "hexnav/velocity_command");
HEXNAV_DDS_TOPIC(hexnav_msg_ExecutiveStatus, "hexnav/executive_status");
HEXNAV_DDS_TOPIC(hexnav_msg_PlannerStatus, "hexnav/planner_status");
HEXNAV_DDS_TOPIC(hexnav_msg_SimClock, "hexnav/sim_clock");
HEXNAV_DDS_TOPIC(hexnav_msg_FlightCommand, "hexnav/flight_command");

#undef HEXNAV_DDS_TOPIC

}  // namespace hexnav::dds
