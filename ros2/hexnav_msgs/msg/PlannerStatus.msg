# Generated from idl/planner_status.idl (hexnav::msg::PlannerStatus) by idl/cmake/ros2_types.cmake; the
# test ros2_msgs_match_idl fails when this file and the IDL differ. On DDS: keyless
# hexnav_msgs::msg::dds_::PlannerStatus_, XCDR1 (docs/dds.md#ros-2-names).
uint32 planner_id
int64 stamp_ns  # ns, the planner's clock
int32 state  # PlannerState
uint32 vehicle_id  # of the latest request
uint64 mission_id  # of the latest request
uint32 plan_id  # of the latest answer
uint64 missions  # mission requests accepted
uint64 replans  # replan requests answered
uint64 rejected  # requests rejected (bad fields)
uint64 no_path  # sound requests with no path
float64 last_runtime_ms  # ms, the latest plan's planner time
string<=255 last_error  # the latest rejection or failure
string<=15 last_flown  # GlobalPath.flown of the latest answer with a path ("icaco", "exact", "caco")
string<=255 last_flown_why  # and its GlobalPath.flown_why

# The enums' values (ROS 2 messages have no enums)
int32 PLANNER_IDLE=0
int32 PLANNER_PLANNING=1
int32 PLANNER_READY=2
int32 PLANNER_FAILED=3
