# hexnav_msgs: the DDS types of the flight system (docs/dds.md). idlc runs at build time and its
# output (C) lives only in the build tree. The generated sources compile into this one library;
# everything else links hexnav_msgs (docs/platform.md: link idlc_generate's target once).
find_package(CycloneDDS 0.10 REQUIRED)

set(HEXNAV_IDL_FILES
  point2.idl cell.idl disk.idl geo_point.idl
  distribution.idl threat_zone_spec.idl uav_param.idl grid_layout.idl plan_algorithm.idl
  fleet_member.idl mission_request.idl
  plan_status.idl global_path.idl
  replan_reason.idl replan_request.idl
  threat_report.idl
  vehicle_state.idl
  exec_mode.idl velocity_command.idl
  cycle_stats.idl hold_reason.idl loop_mode.idl executive_status.idl
  planner_state.idl planner_status.idl
  clock_mode.idl sim_state.idl sky_vehicle.idl sim_clock.idl
  flight_command_kind.idl flight_command.idl)
list(TRANSFORM HEXNAV_IDL_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
# tests/interop runs fastddsgen on them.
set(HEXNAV_IDL_FILES ${HEXNAV_IDL_FILES} PARENT_SCOPE)

idlc_generate(TARGET hexnav_msgs_generated FILES ${HEXNAV_IDL_FILES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR})

add_library(hexnav_msgs STATIC)
# The generated target is the build's own (its INTERFACE sources compile here); the installed
# hexnav::msgs (cmake/hexnav_install.cmake) carries the compiled library and the headers, which
# install to include/hexnav/msgs.
target_link_libraries(hexnav_msgs PRIVATE $<BUILD_INTERFACE:hexnav_msgs_generated> PUBLIC CycloneDDS::ddsc)
target_include_directories(hexnav_msgs PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hexnav/msgs>)
set_target_properties(hexnav_msgs PROPERTIES EXPORT_NAME msgs)
# The generated headers (one per IDL file), for the install rules.
set(HEXNAV_MSGS_HEADERS ${HEXNAV_IDL_FILES})
list(TRANSFORM HEXNAV_MSGS_HEADERS REPLACE "^.*/([^/]+)\\.idl$" "${CMAKE_CURRENT_BINARY_DIR}/\\1.h")
set(HEXNAV_MSGS_HEADERS ${HEXNAV_MSGS_HEADERS} PARENT_SCOPE)
# Generated C is not ours to lint.
set_target_properties(hexnav_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The C++ layer over Cyclone for these types (hexnav_dds).
add_subdirectory(dds)

# Rules every IDL file keeps (idl/README.md), checked here so that a change that breaks them fails
# the build: every struct @final, and no enumerator that is also a system macro
# (idl/cmake/idl_rules.cmake; the test idl_rules_catch_bad_idl proves the checks can fail).
include(cmake/idl_rules.cmake)
hexnav_check_idl_rules("${HEXNAV_IDL_FILES}" ${CMAKE_CURRENT_BINARY_DIR}/idl_names_check.cpp _count)
add_library(hexnav_idl_names_check OBJECT ${CMAKE_CURRENT_BINARY_DIR}/idl_names_check.cpp)
message(STATUS "idl: ${_count} enumerators checked against system macros; every struct @final")
if(HEXNAV_BUILD_TESTS)
  add_test(NAME idl_rules_catch_bad_idl
    COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/idl_rules_test
            -DFIXTURES=${CMAKE_CURRENT_SOURCE_DIR}/test -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/idl_rules_test.cmake)
endif()

# ROS 2's form of the status and state types (docs/dds.md#ros-2-names): keyless copies in module
# hexnav_msgs::msg::dds_, made at build time from the files above (idl/cmake/ros2_types.cmake),
# compiled into hexnav_msgs beside them. The services publish them with --ros2-names.
# ros2/hexnav_msgs/msg/ holds the same types as ROS 2 .msg files; ros2_msgs_match_idl checks them.
set(HEXNAV_ROS2_TYPES point2 cycle_stats vehicle_state executive_status planner_status)
set(HEXNAV_ROS2_TYPES ${HEXNAV_ROS2_TYPES} PARENT_SCOPE)
set(_ros2_dir ${CMAKE_CURRENT_BINARY_DIR}/ros2)
set(HEXNAV_ROS2_IDL_DIR ${_ros2_dir} PARENT_SCOPE)
set(_ros2_idl "")
set(_ros2_src "")
foreach(t ${HEXNAV_ROS2_TYPES})
  list(APPEND _ros2_idl ${_ros2_dir}/ros2_${t}.idl)
  list(APPEND _ros2_src ${CMAKE_CURRENT_SOURCE_DIR}/${t}.idl)
endforeach()
set(HEXNAV_ROS2_IDL_FILES ${_ros2_idl} PARENT_SCOPE)
# Their headers install with the others (hexnav/dds/ros2.hpp includes them).
set(_ros2_headers ${_ros2_idl})
list(TRANSFORM _ros2_headers REPLACE "^.*/([^/]+)\\.idl$" "${CMAKE_CURRENT_BINARY_DIR}/\\1.h")
list(APPEND HEXNAV_MSGS_HEADERS ${_ros2_headers})
set(HEXNAV_MSGS_HEADERS ${HEXNAV_MSGS_HEADERS} PARENT_SCOPE)
string(REPLACE ";" "," _ros2_types_arg "${HEXNAV_ROS2_TYPES}")
add_custom_command(OUTPUT ${_ros2_idl} ${_ros2_dir}/ros2_layout_check.cpp
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${_ros2_dir} -DTYPES=${_ros2_types_arg}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros2_types.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros2_types.cmake ${HEXNAV_IDL_FILES}
  COMMENT "idl: ROS 2 keyless types from ${_ros2_types_arg}"
  VERBATIM)
add_custom_target(hexnav_ros2_idl DEPENDS ${_ros2_idl})
idlc_generate(TARGET hexnav_msgs_ros2_generated FILES ${_ros2_idl} INCLUDES ${_ros2_dir})
target_link_libraries(hexnav_msgs PRIVATE $<BUILD_INTERFACE:hexnav_msgs_ros2_generated>)
# The layout check compiles with the library: a keyless copy that drifted fails the build.
target_sources(hexnav_msgs PRIVATE ${_ros2_dir}/ros2_layout_check.cpp)
if(HEXNAV_BUILD_TESTS)
  add_test(NAME ros2_msgs_match_idl
    COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/ros2_msgs_check
            -DTYPES=${_ros2_types_arg} -DMODE=check -DMSG_DIR=${CMAKE_SOURCE_DIR}/ros2/hexnav_msgs/msg
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros2_types.cmake)
  add_test(NAME ros2_msgs_check_catches_drift
    COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DMSG_DIR=${CMAKE_SOURCE_DIR}/ros2/hexnav_msgs/msg
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/ros2_msgs_drift -DTYPES=${_ros2_types_arg}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros2_types_test.cmake)
  set_tests_properties(ros2_msgs_match_idl ros2_msgs_check_catches_drift PROPERTIES LABELS unit)
endif()

# hexnav_idl_schemas: the IDL text of each topic's type as one self-contained schema (MCAP
# recordings and Foxglove channels: `omgidl`), generated from the files above. Plain strings, no
# DDS: the MCAP side of hexnav links it without Cyclone.
set(HEXNAV_SCHEMA_TOPICS
  "hexnav/mission_request|mission_request.idl|MissionRequest"
  "hexnav/global_path|global_path.idl|GlobalPath"
  "hexnav/replan_request|replan_request.idl|ReplanRequest"
  "hexnav/threat_report|threat_report.idl|ThreatReport"
  "hexnav/vehicle_state|vehicle_state.idl|VehicleState"
  "hexnav/velocity_command|velocity_command.idl|VelocityCommand"
  "hexnav/sim_clock|sim_clock.idl|SimClock"
  "hexnav/executive_status|executive_status.idl|ExecutiveStatus"
  "hexnav/planner_status|planner_status.idl|PlannerStatus"
  "hexnav/flight_command|flight_command.idl|FlightCommand")
string(REPLACE ";" "," _schema_topics_arg "${HEXNAV_SCHEMA_TOPICS}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/idl_schemas.cpp
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/idl_schemas.cpp
          "-DTOPICS=${_schema_topics_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/idl_schemas.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/idl_schemas.cmake ${HEXNAV_IDL_FILES}
  COMMENT "idl: omgidl schema texts of the topics"
  VERBATIM)
add_library(hexnav_idl_schemas STATIC ${CMAKE_CURRENT_BINARY_DIR}/idl_schemas.cpp)
target_include_directories(hexnav_idl_schemas PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/schemas/include>)
target_link_libraries(hexnav_idl_schemas PUBLIC hexnav_options)
