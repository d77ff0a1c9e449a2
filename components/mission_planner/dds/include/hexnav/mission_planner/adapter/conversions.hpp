#pragma once

// Samples <-> the planner's plain types (docs/mission-planner.md#the-dds-service-hexnav-mission-planner).
// Every error names the sample and the field:
//   "replan_request(vehicle 1, mission 7, request 2).avoid[1].radius_m: must be in (0, 1e6], got nan".

#include <cstdint>
#include <optional>
#include <string>

#include "hexnav/common/result.hpp"
#include "hexnav/dds/topics.hpp"
#include "hexnav/mission_planner/adapter/answer.hpp"
#include "hexnav/mission_planner/adapter/mission.hpp"

namespace hexnav::planner::adapter {

// Wire values outside the IDL enum give nullopt (the caller rejects the sample). Read as
// integers, by reference: a sample may carry any 32-bit value, and loading one that is no
// enumerator as the enum type is undefined behaviour.
std::optional<Algorithm> algorithm_from_msg(const hexnav_msg_PlanAlgorithm& a);
std::optional<ReplanReason> reason_from_msg(const hexnav_msg_ReplanReason& r);

// The largest per-mission replan budget a request may ask for, ms (an hour).
inline constexpr double kMaxReplanDeadlineMs = 3.6e6;

// The mission a request describes: hexnav::dds::scenario_from_request (errors
// "mission_request(vehicle V, mission M).FIELD: ..."), for a fleet its members
// (hexnav::dds::fleet_of: Mission::fleet, this vehicle's index, the fleet's separation and the
// speed of the uav: overrides' v_max_mps), a known algorithm and a replan budget: the request's replan_deadline_ms 0 gives the mission
// default_replan_deadline_ms (the service's --replan-deadline-ms; 0 = none), > 0 that many ms
// (at most kMaxReplanDeadlineMs), < 0 none; NaN, inf and larger values are rejected.
Result<Mission> mission_from_request(const hexnav_msg_MissionRequest& r,
                                     double default_replan_deadline_ms = kDefaultReplanDeadlineMs);

// "replan_request(vehicle V, mission M, request K)", the prefix of every error about r.
std::string describe(const hexnav_msg_ReplanRequest& r);

// The largest request_id: its answer's plan_id (1 + request_id) must fit in 32 bits.
inline constexpr std::uint32_t kMaxRequestId = 0xFFFFFFFEu;
// Disk radii the planner accepts, m: (0, kMaxDiskRadius_m].
inline constexpr double kMaxDiskRadius_m = 1e6;

// Checks every field of a replan request but its mission: request_id in 1..kMaxRequestId,
// a known reason, finite from_m, each avoid disk with a finite centre and a radius in (0, 1e6],
// inflation_m finite and >= 0.
Result<Replan> replan_from_request(const hexnav_msg_ReplanRequest& r);
// The rest of the validation: the request must be for the vehicle's current mission.
std::optional<Error> check_mission(const hexnav_msg_ReplanRequest& r, std::uint64_t current_mission_id);

// Fills a GlobalPath from an answer. For a path, `mission` is the mission it belongs to: cost,
// length_km, threat_cost and turns are path_metrics of the cells on the mission's map and costs
// (for a replan, of the new path from its first cell, the vehicle's); key_node_cells are
// key_nodes(grid, cells) and key_nodes_m their centres; optimum_cost and gap_pct the answer's
// certificate (-1 both without one: CACO, or not a path), deadline_hit the answer's. Sequences
// reuse out's buffers.
void to_global_path(const Answer& a, const Mission* mission, std::int64_t stamp_ns, hexnav_msg_GlobalPath& out);

hexnav_msg_PlanStatus to_msg(AnswerStatus s);

}  // namespace hexnav::planner::adapter
