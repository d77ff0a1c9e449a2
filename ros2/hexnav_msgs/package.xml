<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>hexnav_msgs</name>
  <version>0.1.0</version>
  <description>
    The ROS 2 interfaces of hexnav's status and state topics (rt/hexnav/vehicle_state,
    rt/hexnav/executive_status, rt/hexnav/planner_status), published by hexnav's services when
    started with --ros2-names. Field for field the types of hexnav's idl/ (docs/dds.md#ros-2-names).
  </description>
  <maintainer email="hexnav@example.org">hexnav</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
