# Generated from idl/vehicle_state.idl (hexnav::msg::VehicleState) by idl/cmake/ros2_types.cmake; the
# test ros2_msgs_match_idl fails when this file and the IDL differ. On DDS: keyless
# hexnav_msgs::msg::dds_::VehicleState_, XCDR1 (docs/dds.md#ros-2-names).
uint32 vehicle_id
int64 stamp_ns  # ns, mission time at which the state was measured
uint64 seq  # 1, 2, ... per vehicle; the command that answers it echoes it
float64 x_m  # m, map frame, east
float64 y_m  # m, map frame, north
float64 heading_rad  # rad, from +x counter-clockwise, (-pi, pi]
float64 v_mps  # m/s, forward speed, >= 0
float64 omega_radps  # rad/s, turn rate, counter-clockwise positive
