# Mission planner: global path planning (ICACO, the classic CACO, exact Dijkstra).
# core/ is pure algorithm; the DDS adapter and service main come with the DDS flight system.
add_subdirectory(core)
if(HEXNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
