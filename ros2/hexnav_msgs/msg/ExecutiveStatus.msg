# Generated from idl/executive_status.idl (hexnav::msg::ExecutiveStatus) by idl/cmake/ros2_types.cmake; the
# test ros2_msgs_match_idl fails when this file and the IDL differ. On DDS: keyless
# hexnav_msgs::msg::dds_::ExecutiveStatus_, XCDR1 (docs/dds.md#ros-2-names).
uint32 vehicle_id
int64 stamp_ns  # ns, the executive's time
uint64 mission_id  # 0: no mission
int32 mode  # ExecMode
int32 reason  # HoldReason
int32 loop  # LoopMode
bool realtime_sched  # SCHED_FIFO granted
bool memory_locked  # mlockall granted
uint32 plan_id
int32 subpath  # sub-paths completed
int32 key_node  # index of the local goal in the current path
Point2 local_goal_m  # m, map frame
float64 clearance_m  # m, to the nearest known obstacle or pop-up (capped)
int32 known_threats
int32 replans
float32 period_s  # s, the control period
uint32 window_ticks  # ticks in the p50/p99 window
CycleStats cycle
uint64 stale_ticks  # ticks with no fresh vehicle state
uint64 rejected_states  # VehicleState samples rejected (NaN, inf, out of range, stale seq)
uint64 rejected_paths  # GlobalPath samples rejected
uint64 rejected_threats  # ThreatReport samples rejected
uint64 rejected_missions  # MissionRequest samples rejected
uint64 fallbacks  # IDWA fallbacks
uint64 sync_timeouts  # lockstep ticks stepped without the samples SimClock announced
bool planner_alive  # a mission planner's status writer is alive (liveliness)
uint64 replan_retries  # replan requests asked again after replan_timeout_s
uint64 replans_unanswered  # holds with HOLD_REPLAN_UNANSWERED
uint64 command_seq  # the latest FlightCommand answered (0: none yet)
bool command_accepted  # its answer
string<=127 command_reason  # why it was rejected (empty when accepted)
uint64 commands_accepted  # FlightCommands accepted
uint64 commands_rejected  # FlightCommands rejected (bad kind, NaN/off-map goal, stale seq, no mission, flight over)
string<=255 last_error  # the latest rejection, with the field that was wrong

# The enums' values (ROS 2 messages have no enums)
int32 MODE_IDLE=0
int32 MODE_FOLLOWING=1
int32 MODE_AVOIDING=2
int32 MODE_HOLDING=3
int32 MODE_ARRIVED=4
int32 MODE_ABORTED=5
int32 HOLD_NONE=0
int32 HOLD_STATE_STALE=1
int32 HOLD_STATE_INVALID=2
int32 HOLD_REPLAN_PENDING=3
int32 HOLD_NO_PATH=4
int32 HOLD_REPLAN_LIMIT=5
int32 HOLD_KEY_NODE_COVERED=6
int32 HOLD_SUBPATH_BLOCKED=7
int32 HOLD_ABORT_REQUESTED=8
int32 HOLD_REPLAN_UNANSWERED=9
int32 HOLD_COMMANDED=10
int32 HOLD_NEW_GOAL=11
int32 HOLD_SEPARATION=12
int32 HOLD_THREATS_UNKNOWN=13
int32 HOLD_GIVE_WAY=14
int32 LOOP_REALTIME=0
int32 LOOP_LOCKSTEP=1
