# hexnav_flight: the offline closed loop (`hexnav fly`): vehicle model, pop-ups, the executive
# and the planner in one process, in simulated time. No DDS.
add_library(hexnav_flight src/flight.cpp src/recorder.cpp src/report.cpp src/campaign.cpp src/fleet.cpp src/loop.cpp)
target_include_directories(hexnav_flight PUBLIC include)
target_link_libraries(hexnav_flight
  PUBLIC hexnav_executive_core hexnav_mission_planner_core hexnav_common hexnav_options
  PRIVATE hexnav_threat_field hexnav_viz hexnav_rt nlohmann_json::nlohmann_json fmt::fmt)

hexnav_add_test(NAME flight_tests
  SOURCES test/flight_test.cpp
  LIBS hexnav_flight hexnav_scenario_file
  LABELS unit)

# The seeded pop-up campaign (docs/experiments.md#pop-up-campaign): a tool, not a test.
add_executable(popup_campaign tools/popup_campaign.cpp)
target_link_libraries(popup_campaign PRIVATE hexnav_flight hexnav_scenario_file)
