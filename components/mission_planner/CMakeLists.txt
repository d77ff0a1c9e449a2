# Mission planner: global path planning (ICACO, the classic CACO, exact Dijkstra).
# core/ is pure algorithm; dds/ the DDS adapter; main.cpp the hexnav-mission-planner service.
add_subdirectory(core)
add_subdirectory(dds)
if(HEXNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()

add_executable(hexnav-mission-planner main.cpp)
target_link_libraries(hexnav-mission-planner PRIVATE hexnav_mission_planner_dds hexnav_log CLI11::CLI11 hexnav_options)

if(TARGET mission_planner_dds_tests)
  # The executable's own test runs it as a child process.
  add_dependencies(mission_planner_dds_tests hexnav-mission-planner)
  target_compile_definitions(mission_planner_dds_tests PRIVATE HEXNAV_MISSION_PLANNER_PATH="$<TARGET_FILE:hexnav-mission-planner>")
endif()
