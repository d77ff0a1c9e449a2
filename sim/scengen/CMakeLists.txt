# Seeded random scenario generator (docs/scenarios.md): library + `hexnav generate`.
add_library(hexnav_scengen src/generator.cpp src/popups.cpp)
target_include_directories(hexnav_scengen PUBLIC include)
target_link_libraries(hexnav_scengen PUBLIC hexnav_common PRIVATE fmt::fmt)

# The pop-up tests place on exact optimum paths, hence the planner (tests only: the library
# itself takes any path).
hexnav_add_test(NAME scengen_tests SOURCES test/generator_test.cpp test/popups_test.cpp
  LIBS hexnav_scengen hexnav_mission_planner_core hexnav_scenario_file
  LABELS unit)
