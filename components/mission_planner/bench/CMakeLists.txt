add_executable(hexnav_bench_planner planner_bench.cpp)
target_link_libraries(hexnav_bench_planner PRIVATE hexnav_mission_planner_core benchmark::benchmark hexnav_options)
# Quality and time at scale on generated maps (docs/mission-planner.md#icaco-at-scale).
add_executable(hexnav_bench_planner_scale planner_scale.cpp)
target_link_libraries(hexnav_bench_planner_scale PRIVATE hexnav_mission_planner_core hexnav_scengen hexnav_options)
