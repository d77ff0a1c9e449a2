# hexnav_mission_planner_dds: the mission planner's DDS adapter (docs/mission-planner.md#the-dds-service-hexnav-mission-planner):
# requests to missions and replans, answers to GlobalPath, and the PlannerService the
# hexnav-mission-planner executable runs.
add_library(hexnav_mission_planner_dds
  src/mission.cpp
  src/answer.cpp
  src/conversions.cpp
  src/planner_service.cpp
)
target_include_directories(hexnav_mission_planner_dds PUBLIC include)
find_package(fmt REQUIRED)
target_link_libraries(hexnav_mission_planner_dds PUBLIC hexnav_mission_planner_core hexnav_dds hexnav_options Threads::Threads
  PRIVATE hexnav_log fmt::fmt)

hexnav_add_test(NAME mission_planner_dds_tests
  SOURCES
    test/conversions_test.cpp
    test/planner_service_test.cpp
    test/planner_service_limits_test.cpp
    test/planner_service_options_test.cpp
  LIBS hexnav_mission_planner_dds hexnav_scenario_file
  LABELS unit concurrency dds)
