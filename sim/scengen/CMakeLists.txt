# Seeded random scenario generator (docs/scenarios.md): library + `hexnav generate`.
add_library(hexnav_scengen src/generator.cpp)
target_include_directories(hexnav_scengen PUBLIC include)
target_link_libraries(hexnav_scengen PUBLIC hexnav_common)

hexnav_add_test(NAME scengen_tests SOURCES test/generator_test.cpp LIBS hexnav_scengen)
