# hexnav_msgs: the DDS types of the flight system (docs/dds.md). idlc runs at build time and its
# output (C) lives only in the build tree. The generated sources compile into this one library;
# everything else links hexnav_msgs (docs/platform.md: link idlc_generate's target once).
find_package(CycloneDDS 0.10 REQUIRED)

set(HEXNAV_IDL_FILES
  point2.idl cell.idl disk.idl
  distribution.idl threat_zone_spec.idl uav_param.idl grid_layout.idl plan_algorithm.idl
  mission_request.idl
  plan_status.idl global_path.idl
  replan_reason.idl replan_request.idl
  threat_report.idl
  vehicle_state.idl
  exec_mode.idl velocity_command.idl
  cycle_stats.idl hold_reason.idl loop_mode.idl executive_status.idl
  planner_state.idl planner_status.idl
  clock_mode.idl sim_state.idl sim_clock.idl
  flight_command_kind.idl flight_command.idl)
list(TRANSFORM HEXNAV_IDL_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)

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
