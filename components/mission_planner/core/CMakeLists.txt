add_library(hexnav_mission_planner_core
  src/plan.cpp
  src/exact.cpp
  src/ant_colony.cpp
  src/icaco.cpp
  src/caco.cpp
  src/planner.cpp
  src/replan.cpp
  src/fleet.cpp
)
target_include_directories(hexnav_mission_planner_core PUBLIC include)
target_link_libraries(hexnav_mission_planner_core PUBLIC hexnav_common Threads::Threads)

hexnav_add_test(NAME mission_planner_core_tests
  SOURCES
    test/exact_test.cpp
    test/icaco_test.cpp
    test/caco_test.cpp
    test/readings_test.cpp
    test/planner_test.cpp
    test/replan_test.cpp
    test/anytime_test.cpp
    test/fleet_test.cpp
    test/worker_pool_test.cpp
  LIBS hexnav_mission_planner_core hexnav_scenario_file
  LABELS unit concurrency)
