# Pictures: SVG maps with paths, threat zones and key nodes; SVG line charts.
add_library(hexnav_viz src/svg.cpp src/map_svg.cpp src/chart_svg.cpp)
target_include_directories(hexnav_viz PUBLIC include)
target_link_libraries(hexnav_viz PUBLIC hexnav_common PRIVATE fmt::fmt)

hexnav_add_test(NAME viz_tests SOURCES test/svg_test.cpp LIBS hexnav_viz
  LABELS unit)
