add_library(hexnav_bridge_dds src/tap.cpp src/recorder.cpp src/cdr.cpp src/bridge_service.cpp src/options.cpp)
target_include_directories(hexnav_bridge_dds PUBLIC include)
target_link_libraries(hexnav_bridge_dds PUBLIC hexnav_bridge_core hexnav_dds hexnav_mcap hexnav_options CLI11::CLI11
  PRIVATE hexnav_scenario_file hexnav_idl_schemas nlohmann_json::nlohmann_json)

hexnav_add_test(NAME bridge_dds_tests
  SOURCES test/bridge_service_test.cpp test/options_test.cpp test/bridge_exe_test.cpp
  LIBS hexnav_bridge_dds nlohmann_json::nlohmann_json
  LABELS concurrency dds)
