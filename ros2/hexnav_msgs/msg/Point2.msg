# Generated from idl/point2.idl (hexnav::msg::Point2) by idl/cmake/ros2_types.cmake; the
# test ros2_msgs_match_idl fails when this file and the IDL differ. On DDS: keyless
# hexnav_msgs::msg::dds_::Point2_, XCDR1 (docs/dds.md#ros-2-names).
float64 x_m  # m, map frame, east
float64 y_m  # m, map frame, north
