# hexnav_common: the world model (grids, maps, threats, uncertain costs, the cost function,
# scenario files). Pure C++: no DDS, no IDL-generated headers.
add_library(hexnav_common
  src/grid.cpp
  src/map.cpp
  src/uncertain.cpp
  src/cost.cpp
  src/path.cpp
  src/scenario.cpp
)
target_include_directories(hexnav_common PUBLIC include)
target_link_libraries(hexnav_common PUBLIC hexnav_options PRIVATE yaml-cpp)

hexnav_add_test(NAME common_tests
  SOURCES
    test/grid_test.cpp
    test/map_test.cpp
    test/uncertain_test.cpp
    test/cost_test.cpp
    test/path_test.cpp
    test/scenario_test.cpp
  LIBS hexnav_common)
