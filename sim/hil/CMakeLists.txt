# hexnav_hil + hexnav-sim: the hardware-in-the-loop simulator of the DDS flight system
# (docs/hil-sim.md): ground station, vehicle, pop-up sensors and clock over DDS, recording with
# hexnav_flight's FlightRecorder so a lockstep mission gives `hexnav fly`'s record.
add_library(hexnav_hil src/options.cpp src/simulator.cpp src/report.cpp src/run.cpp)
target_include_directories(hexnav_hil PUBLIC include)
target_link_libraries(hexnav_hil
  PUBLIC hexnav_flight hexnav_dds hexnav_options
  PRIVATE hexnav_executive_dds CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(hexnav-sim main.cpp)
target_link_libraries(hexnav-sim PRIVATE hexnav_hil hexnav_options)

hexnav_add_test(NAME hil_tests
  SOURCES test/recorder_test.cpp test/sim_args_test.cpp test/sim_dds_test.cpp
  LIBS hexnav_hil hexnav_executive_dds nlohmann_json::nlohmann_json
  LABELS concurrency dds process)
if(TARGET hil_tests)
  # The argument tests run hexnav-sim and hexnav (hexnav mission) as processes.
  target_compile_definitions(hil_tests PRIVATE HEXNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  target_include_directories(hil_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  add_dependencies(hil_tests hexnav-sim hexnav)
endif()
