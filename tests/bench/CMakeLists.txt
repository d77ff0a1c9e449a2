# Cross-component benchmarks (they fly whole missions, so they link sim/ libraries, which no
# component may). The DDS benchmarks are scripts (dds_bench.sh).

# `hexnav_bench_executive [SCENARIO [POPUPS]]`: IDWA cycle times (swept vs per-point), FCL
# queries and allocations per cycle, wall time of a 30x30 flight (docs/executive.md#benchmarks).
add_executable(hexnav_bench_executive executive_bench.cpp)
target_link_libraries(hexnav_bench_executive PRIVATE hexnav_flight hexnav_scenario_file hexnav_executive_core hexnav_scengen hexnav_options)
target_compile_definitions(hexnav_bench_executive PRIVATE HEXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The allocation counter the tests use (replaces operator new and malloc in this executable).
target_include_directories(hexnav_bench_executive PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# `hexnav_bench_fleet [FLEET_SCENARIO]`: the 8-vehicle fleet flown offline (wall time, planner
# time per vehicle) and IDWA's cycle with 0, 4 and 8 other vehicles (docs/flight.md#fleets).
add_executable(hexnav_bench_fleet fleet_bench.cpp)
target_link_libraries(hexnav_bench_fleet PRIVATE hexnav_flight hexnav_scenario_file hexnav_executive_core hexnav_threat_field hexnav_options)
target_compile_definitions(hexnav_bench_fleet PRIVATE HEXNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(hexnav_bench_fleet PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# `hexnav_bench_planner_scale [--size N] [--maps K] [--kind cells|scengen|library:NAME] ...`:
# ICACO's optimum hits, gap and time on seeded maps it was never tuned on, against plan_exact,
# with the ratio to Dijkstra 1000x1000 (docs/mission-planner.md#icaco-at-scale). Here, not in
# components/mission_planner/bench, because it links the scenario generator (sim/scengen).
add_executable(hexnav_bench_planner_scale planner_scale.cpp)
target_link_libraries(hexnav_bench_planner_scale PRIVATE hexnav_mission_planner_core hexnav_scenario_file hexnav_scengen hexnav_options)

# `hexnav_bench_bridge_feed VEHICLES HZ SECONDS DOMAIN`: the source of tests/bench/bridge_bench.sh
# (VehicleState stamped with the wall clock, for hexnav-bridge's latency; docs/bridge.md#benchmarks).
# tests/web defines it first when the tests are built (its secured test runs it too).
if(NOT TARGET hexnav_bench_bridge_feed)
  add_executable(hexnav_bench_bridge_feed bridge_feed.cpp)
  target_link_libraries(hexnav_bench_bridge_feed PRIVATE hexnav_dds hexnav_options)
endif()
