# hexnav_hil + hexnav-sim: the hardware-in-the-loop simulator of the DDS flight system
# (docs/hil-sim.md): ground station, vehicle, pop-up sensors and clock over DDS, recording with
# hexnav_flight's FlightRecorder so a lockstep mission gives `hexnav fly`'s record.
add_library(hexnav_hil
  src/options.cpp src/topics.cpp src/ground_station.cpp src/vehicle.cpp src/sensors.cpp src/sim_clock.cpp
  src/clock.cpp src/mission.cpp src/fleet_mission.cpp src/progress.cpp src/report.cpp src/run.cpp)
target_include_directories(hexnav_hil PUBLIC include)
target_link_libraries(hexnav_hil
  PUBLIC hexnav_flight hexnav_scenario_file hexnav_dds hexnav_rt hexnav_log hexnav_options
  PRIVATE hexnav_executive_wire CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)

add_executable(hexnav-sim main.cpp)
target_link_libraries(hexnav-sim PRIVATE hexnav_hil hexnav_options)

# --progress's arithmetic (the distance left along a plan, the line); the line itself needs a
# terminal: tests/dds/progress_tty_test.sh runs `hexnav mission` under script(1). Compiled from
# its one source rather than linking hexnav_hil, so that the asan stage (label unit) does not
# build the whole simulator for it.
hexnav_add_test(NAME hil_progress_tests
  SOURCES test/progress_test.cpp src/progress.cpp
  LIBS hexnav_common
  LABELS unit)
if(TARGET hil_progress_tests)
  target_include_directories(hil_progress_tests PRIVATE include)
endif()

hexnav_add_test(NAME hil_tests
  SOURCES test/recorder_test.cpp test/sim_args_test.cpp test/sim_dds_test.cpp
    test/mission_player.cpp test/clock_test.cpp test/fleet_clock_test.cpp test/vehicle_test.cpp test/ground_station_test.cpp test/sensors_test.cpp
  LIBS hexnav_hil hexnav_executive_wire nlohmann_json::nlohmann_json
  LABELS concurrency dds process)
if(TARGET hil_tests)
  # The argument tests run hexnav-sim and hexnav (hexnav mission) as processes.
  target_compile_definitions(hil_tests PRIVATE HEXNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  target_include_directories(hil_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  add_dependencies(hil_tests hexnav-sim hexnav)
endif()
