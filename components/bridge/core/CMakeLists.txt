add_library(hexnav_bridge_core src/scene.cpp src/protocol.cpp src/hub.cpp)
target_include_directories(hexnav_bridge_core PUBLIC include)
target_link_libraries(hexnav_bridge_core PUBLIC hexnav_common hexnav_options PRIVATE nlohmann_json::nlohmann_json)

hexnav_add_test(NAME bridge_core_tests
  SOURCES test/protocol_test.cpp test/hub_test.cpp
  LIBS hexnav_bridge_core nlohmann_json::nlohmann_json
  LABELS unit concurrency)
