# hexnav_dds: the C++ layer over Cyclone's C API for the types of idl/ (docs/dds.md#the-c-layer):
# RAII entities, the QoS profiles, topic traits of the generated types, the loopback config and
# the MissionRequest <-> Scenario conversion the three services share. It lives beside the types,
# not in common/: common/ and every components/*/core never include DDS
# (tests/architecture_test.cpp checks).
add_library(hexnav_dds src/dds.cpp src/config.cpp src/mission.cpp src/security.cpp)
target_include_directories(hexnav_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(hexnav_dds PROPERTIES EXPORT_NAME dds)
target_link_libraries(hexnav_dds PUBLIC hexnav_msgs hexnav_common hexnav_options PRIVATE OpenSSL::Crypto)

hexnav_add_test(NAME dds_layer_tests
  SOURCES test/dds_layer_test.cpp test/mission_conversion_test.cpp
  LIBS hexnav_dds hexnav_scenario_file
  LABELS unit concurrency dds)

hexnav_add_test(NAME dds_alloc_tests
  SOURCES test/dds_alloc_test.cpp
  LIBS hexnav_dds
  LABELS alloc dds)
