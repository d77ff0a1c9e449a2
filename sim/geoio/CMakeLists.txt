# hexnav_geoio: missions on the Earth's formats (docs/scenarios.md#qgroundcontrol-plans,
# docs/cli.md#hexnav-export): QGroundControl plans in and out, GeoJSON and KML out.
add_library(hexnav_geoio src/qgc_plan.cpp src/geojson.cpp)
target_include_directories(hexnav_geoio PUBLIC include)
target_link_libraries(hexnav_geoio PUBLIC hexnav_common PRIVATE hexnav_scenario_file nlohmann_json::nlohmann_json fmt::fmt hexnav_options)

hexnav_add_test(NAME geoio_tests SOURCES test/qgc_plan_test.cpp
  LIBS hexnav_geoio hexnav_scenario_file nlohmann_json::nlohmann_json fmt::fmt
  LABELS unit)
