# hexnav_common: the world model (grids, maps, threats, uncertain costs, the cost function, what
# a scenario is). Pure C++: no DDS, no IDL-generated headers.
add_library(hexnav_common
  src/grid.cpp
  src/map.cpp
  src/uncertain.cpp
  src/cost.cpp
  src/path.cpp
  src/scenario.cpp
  src/vehicle.cpp
  src/files.cpp
  src/stop_signals.cpp
  src/child_process.cpp
  src/heap.cpp
  src/geodetic.cpp
  src/fence.cpp
)
target_include_directories(hexnav_common PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(hexnav_common PROPERTIES EXPORT_NAME common)
target_link_libraries(hexnav_common PUBLIC hexnav_options Threads::Threads PRIVATE ${GeographicLib_LIBRARIES})
target_include_directories(hexnav_common SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})

# hexnav_scenario_file: reading and writing scenario files (yaml-cpp). Apart from hexnav_common so
# that the services that receive a typed MissionRequest (planner, executive) do not link a
# scenario parser at all (tests/architecture_test.cpp checks); the CLI, the simulator, the
# bridge's --scenario and the generators link it.
add_library(hexnav_scenario_file src/scenario_file.cpp)
target_link_libraries(hexnav_scenario_file PUBLIC hexnav_common hexnav_options PRIVATE yaml-cpp)
set_target_properties(hexnav_scenario_file PROPERTIES EXPORT_NAME scenario_file)

hexnav_add_test(NAME common_tests
  SOURCES
    test/grid_test.cpp
    test/map_test.cpp
    test/uncertain_test.cpp
    test/cost_test.cpp
    test/path_test.cpp
    test/scenario_test.cpp
    test/scenario_rules_test.cpp
    test/scenario_fleet_test.cpp
    test/vehicle_test.cpp
    test/param_table_test.cpp
    test/stop_signals_test.cpp
    test/child_process_test.cpp
    test/heap_test.cpp
    test/geodetic_test.cpp
  LIBS hexnav_scenario_file
  LABELS unit concurrency)

# hexnav_threat_field: obstacles and pop-ups as FCL collision objects for distance queries
# (IDWA, the simulator's violation monitor). Separate from hexnav_common so that the planners
# do not link FCL. FCL types stay inside src/ (pimpl).
add_library(hexnav_threat_field src/threat_field.cpp)
target_link_libraries(hexnav_threat_field PUBLIC hexnav_common hexnav_options PRIVATE fcl)

hexnav_add_test(NAME threat_field_tests
  SOURCES test/threat_field_test.cpp test/threat_field_brute_test.cpp
  LIBS hexnav_threat_field
  LABELS unit)

# Replaces global operator new/delete with counting versions, so it cannot share an executable.
hexnav_add_test(NAME threat_field_alloc_tests
  SOURCES test/threat_field_alloc_test.cpp
  LIBS hexnav_threat_field
  LABELS alloc)

if(HEXNAV_BUILD_BENCH)
  add_executable(hexnav_bench_threat_field bench/threat_field_bench.cpp)
  target_link_libraries(hexnav_bench_threat_field PRIVATE hexnav_threat_field hexnav_options benchmark::benchmark_main)
endif()

# hexnav_rt (periodic loops, histograms, percentiles, RT privileges) and hexnav_log (spdlog).
add_subdirectory(rt)
add_subdirectory(log)
# hexnav_mcap: the MCAP writer of the recordings (docs/recording.md).
add_subdirectory(mcap)
