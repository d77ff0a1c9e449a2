# hexnav_msgs: ROS 2 interfaces of hexnav's status and state topics (docs/dds.md#ros-2-names).
# Built by colcon in a ROS 2 workspace (this directory is not part of hexnav's own CMake build);
# the .msg files are made from idl/ and checked against it by hexnav's test ros2_msgs_match_idl.
cmake_minimum_required(VERSION 3.8)
project(hexnav_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Point2.msg"
  "msg/CycleStats.msg"
  "msg/VehicleState.msg"
  "msg/ExecutiveStatus.msg"
  "msg/PlannerStatus.msg")

ament_export_dependencies(rosidl_default_runtime)
ament_package()
