# DDS integration tests: the three services as separate processes on loopback, each case on its
# own DDS domain; and the three services on three network-namespace hosts (needs root).
foreach(service hexnav-mission-planner hexnav-executive hexnav-sim)
  if(NOT TARGET ${service})
    message(STATUS "tests/dds: ${service} not defined yet, DDS integration tests skipped")
    return()
  endif()
endforeach()

hexnav_add_test(NAME dds_mission_tests
  SOURCES mission_dds_test.cpp failsafe_dds_test.cpp loss_dds_test.cpp
  LIBS hexnav_dds hexnav_scenario_file nlohmann_json::nlohmann_json
  LABELS dds process)
add_dependencies(dds_mission_tests hexnav hexnav-mission-planner hexnav-executive hexnav-sim)
target_compile_definitions(dds_mission_tests PRIVATE HEXNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# Fleets (docs/hil-sim.md#fleets): lockstep = hexnav fly's fleet; real time, and an executive
# killed and restarted (long: tens of seconds of wall time each).
hexnav_add_test(NAME dds_fleet_tests
  SOURCES fleet_dds_test.cpp
  LIBS hexnav_dds nlohmann_json::nlohmann_json
  LABELS dds process)
hexnav_add_test(NAME dds_fleet_realtime_tests
  SOURCES fleet_realtime_dds_test.cpp
  LIBS hexnav_dds nlohmann_json::nlohmann_json
  LABELS dds process long)
foreach(t dds_fleet_tests dds_fleet_realtime_tests)
  add_dependencies(${t} hexnav hexnav-mission-planner hexnav-executive hexnav-sim)
  target_compile_definitions(${t} PRIVATE HEXNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
endforeach()

# DDS Security (docs/security.md): secured mission, intruders, refused credentials.
hexnav_add_test(NAME dds_security_tests
  SOURCES security_dds_test.cpp security_separation_dds_test.cpp
  LIBS hexnav_dds hexnav_bridge_dds hexnav_scenario_file nlohmann_json::nlohmann_json
  LABELS dds process)
add_dependencies(dds_security_tests hexnav hexnav-mission-planner hexnav-executive hexnav-sim)
target_compile_definitions(dds_security_tests PRIVATE HEXNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

add_test(NAME dds_netns_three_hosts
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_mission.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR})
set_tests_properties(dds_netns_three_hosts PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  LABELS "dds;process")

add_test(NAME dds_netns_three_hosts_secured
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_mission.sh --secure ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR})
set_tests_properties(dds_netns_three_hosts_secured PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
  LABELS "dds;process")

add_test(NAME dds_service_units
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/units_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR} 69)
set_tests_properties(dds_service_units PROPERTIES TIMEOUT 120 LABELS "dds;process")

# hexnav mission's progress line: on a terminal (script(1)'s pty) it shows, otherwise not.
add_test(NAME dds_mission_progress_tty
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/progress_tty_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR} 71)
set_tests_properties(dds_mission_progress_tty PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS "dds;process")

# The lockstep (one vehicle: terrain-30-popups; a fleet: fleet-cross-4), real-time and loss (10 %,
# lockstep and real time) cases again on a user's plain config (tests/dds/cyclonedds-plain.xml:
# Cyclone's own timing, as deploy/cyclonedds-multihost.xml): the cases tagged [plain], on domains
# of their own (210..229; tests/dds/services.hpp).
foreach(t dds_mission_tests dds_fleet_tests)
  add_test(NAME ${t}_plain COMMAND ${t} "[plain]")
  set_tests_properties(${t}_plain PROPERTIES
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    ENVIRONMENT "HEXNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR};HEXNAV_TEST_DDS_CONFIG=tests/dds/cyclonedds-plain.xml"
    TIMEOUT 600 LABELS "dds;process")
endforeach()
