#pragma once

// The executive service's DDS entities (private to service.cpp): the participant, a reader or
// writer per topic (docs/dds.md#topics), the waitsets the loop and the supervisor block on,
// and the samples the loop takes and writes in place.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "hexnav/dds/endpoint.hpp"
#include "hexnav/dds/ros2.hpp"
#include "hexnav/executive/adapter/input_stage.hpp"
#include "hexnav/executive/adapter/service.hpp"

namespace hexnav::executive::adapter {

struct ExecutiveService::Endpoints {
  // lockstep: the state and clock readers are best effort (dds::profile::lockstep_reader): the
  // simulator's hand-over sends a tick again until it is answered, never waiting on Cyclone's
  // repair (docs/dds.md#lockstep).
  // Secured, the vehicles' topics are partitioned (docs/security.md#vehicles-are-separated): the
  // command is written in v<vehicle_id>, threats and states (every vehicle's: a fleet; lockstep:
  // its own only) read in any partition and checked per writer by the input stage.
  Endpoints(dds_domainid_t domain, dds_duration_t command_deadline, bool lockstep, std::uint32_t vehicle_id)
      : participant(domain),
        mission_topic(participant, dds::profile::mission_request()),
        mission(participant, mission_topic, dds::profile::mission_request()),
        path_topic(participant, dds::profile::global_path()),
        path(participant, path_topic, dds::profile::global_path()),
        threat_topic(participant, dds::profile::threat_report()),
        threat(participant, threat_topic, dds::profile::threat_report(), dds::any_partition(), threat_writers),
        state_topic(participant, dds::profile::vehicle_state()),
        // Lockstep: this vehicle's own states only (dds::lockstep_state_partitions), the fleet's
        // others come in the clock (SimClock.sky); real time: every vehicle's.
        state(participant, state_topic, lockstep ? dds::profile::lockstep_reader(dds::profile::vehicle_state()) : dds::profile::vehicle_state(),
              state_partitions(lockstep, vehicle_id), state_writers),
        clock_topic(participant, dds::profile::sim_clock()),
        // A fleet's clocks are each in their vehicle's partition when plain (dds::fleet_clock_partition):
        // this reader takes the default partition's (a lone vehicle's) and its own vehicle's.
        clock(participant, own_clocks_only(clock_topic, &own_vehicle, vehicle_id),
              lockstep ? dds::profile::lockstep_reader(dds::profile::sim_clock()) : dds::profile::sim_clock(),
              dds::clock_reader_partitions(vehicle_id)),
        planner_topic(participant, dds::profile::planner_status()),
        planner(participant, planner_topic, dds::profile::planner_status()),
        command_topic(participant, dds::profile::velocity_command()),
        command(participant, command_topic, dds::profile::velocity_command(command_deadline), dds::vehicle_partition(vehicle_id)),
        flight_command_topic(participant, dds::profile::flight_command()),
        flight_command(participant, flight_command_topic, dds::profile::flight_command()),
        replan_topic(participant, dds::profile::replan_request()),
        replan(participant, replan_topic, dds::profile::replan_request(), dds::vehicle_partition(vehicle_id)),
        status_topic(participant, dds::profile::executive_status()),
        // secured: in its vehicle's partition v<N>, as its permissions allow (readers check it)
        status(participant, status_topic, dds::profile::executive_status(), dds::vehicle_partition(vehicle_id)),
        stop_guard(participant),
        mission_posted(participant),
        loop_ws(participant),
        sync_ws(participant),
        supervisor_ws(participant),
        clock_unread(dds::check(dds_create_readcondition(clock.handle(), DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE |
                                                                               DDS_ANY_INSTANCE_STATE),
                                "sim_clock")),
        inputs{path, threat, state, &flight_command, &state_writers, &threat_writers} {
    dds::reserve(clock_sample->sky, kMaxSky);  // read into without allocating
    // Secured: this vehicle's own states are read in its partition v<N> only, by a reader of
    // their own: a writer in another partition never matches it, so a forged state keyed this
    // vehicle (another vehicle's key, its writer in its own partition) cannot displace a real
    // one in this reader's keep-last history before the loop takes it. `state` ("*") still
    // takes the fleet's others, and counts such forgeries of this vehicle.
    // Lockstep needs none: `state` is in v<N> alone then.
    if (dds::credentials_in_use() && !lockstep) {
      own_state.emplace(participant, state_topic,
                        lockstep ? dds::profile::lockstep_reader(dds::profile::vehicle_state()) : dds::profile::vehicle_state(),
                        dds::vehicle_partition(vehicle_id), own_state_writers);
      inputs.own_state = &*own_state;
      inputs.own_state_writers = &own_state_writers;
    }
  }

  static std::vector<std::string> state_partitions(bool lockstep, std::uint32_t vehicle_id) {
    if (lockstep) return dds::lockstep_state_partitions(vehicle_id);
    std::string any = dds::any_partition();
    if (any.empty()) return {};
    return {std::move(any)};
  }

  // SimClock of this vehicle only: a fleet's other clocks never reach the reader's history, so
  // they never wake the loop (a topic filter, set before the reader is created). The filter runs
  // on Cyclone's receive thread: the id is an atomic, stored (release) before the filter is set.
  static bool own_clock(const void* sample, void* id) {
    return static_cast<const hexnav_msg_SimClock*>(sample)->vehicle_id ==
           static_cast<const std::atomic<std::uint32_t>*>(id)->load(std::memory_order_acquire);
  }
  static const dds::Topic<hexnav_msg_SimClock>& own_clocks_only(const dds::Topic<hexnav_msg_SimClock>& t, std::atomic<std::uint32_t>* id,
                                                               std::uint32_t vehicle_id) {
    id->store(vehicle_id, std::memory_order_release);
    dds::check(dds_set_topic_filter_and_arg(t.handle(), &own_clock, id), "sim_clock filter");
    return t;
  }

  std::atomic<std::uint32_t> own_vehicle{0};
  dds::Participant participant;
  // Whom the state and threat readers' writers speak for, filled by the readers' listeners as
  // writers match (Cyclone's threads), read by the loop (before the readers: outlives them).
  dds::WriterPartitions state_writers, threat_writers, own_state_writers;
  dds::Topic<hexnav_msg_MissionRequest> mission_topic;
  dds::Reader<hexnav_msg_MissionRequest> mission;
  dds::Topic<hexnav_msg_GlobalPath> path_topic;
  dds::Reader<hexnav_msg_GlobalPath> path;
  dds::Topic<hexnav_msg_ThreatReport> threat_topic;
  dds::Reader<hexnav_msg_ThreatReport> threat;
  dds::Topic<hexnav_msg_VehicleState> state_topic;
  dds::Reader<hexnav_msg_VehicleState> state;
  std::optional<dds::Reader<hexnav_msg_VehicleState>> own_state;  // secured: this vehicle's, in v<N>
  dds::Topic<hexnav_msg_SimClock> clock_topic;
  dds::Reader<hexnav_msg_SimClock> clock;
  dds::Topic<hexnav_msg_PlannerStatus> planner_topic;
  dds::Reader<hexnav_msg_PlannerStatus> planner;
  dds::Topic<hexnav_msg_VelocityCommand> command_topic;
  dds::Writer<hexnav_msg_VelocityCommand> command;
  dds::Topic<hexnav_msg_FlightCommand> flight_command_topic;
  dds::Reader<hexnav_msg_FlightCommand> flight_command;
  dds::Topic<hexnav_msg_ReplanRequest> replan_topic;
  dds::Writer<hexnav_msg_ReplanRequest> replan;
  dds::Topic<hexnav_msg_ExecutiveStatus> status_topic;
  dds::Writer<hexnav_msg_ExecutiveStatus> status;
  // --ros2-names: the status again on rt/hexnav/executive_status (docs/dds.md#ros-2-names).
  dds::Ros2Mirror<hexnav_msg_ExecutiveStatus> ros2_status;
  dds::GuardCondition stop_guard;
  // The supervisor posted a mission: the lockstep loop swaps it in at once (its status then says
  // it flies the plan, which the simulator waits for before its first tick), not at its next
  // wake-up (up to 100 ms later when the path came first).
  dds::GuardCondition mission_posted;
  dds::WaitSet loop_ws;        // lockstep: clock, inputs, stop
  dds::WaitSet sync_ws;        // lockstep sync: inputs, stop
  dds::WaitSet supervisor_ws;  // missions, stop
  // SimClock is read, not taken: the sample stays in the reader's history until the next one
  // replaces it, so it is freed by the thread that delivers the next (the one that allocated
  // it), not by the loop. Freeing it on the loop moved Cyclone's pooled samples between the
  // threads' free-list slots, which now and then mallocs a free-list magazine on the loop
  // (executive_dds_alloc_tests, lockstep). The loop waits on, and reads, unread samples only.
  dds_entity_t clock_unread;  // a read condition of `clock` (deleted with it)
  dds_return_t read_clock(dds_sample_info_t& info) noexcept {
    void* ptr = clock_sample.get();
    return dds_read_mask(clock.handle(), &ptr, &info, 1, 1, DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE);
  }
  dds::Sample<hexnav_msg_SimClock> clock_sample;
  InputReaders inputs;
  hexnav_msg_VelocityCommand command_sample{};
};

}  // namespace hexnav::executive::adapter
