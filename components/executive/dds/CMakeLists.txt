# hexnav_executive_dds: the executive's DDS adapter (docs/executive.md#the-dds-service):
# conversions between samples and core types, and the real-time / lockstep service loop.
add_library(hexnav_executive_dds src/modes.cpp)
target_include_directories(hexnav_executive_dds PUBLIC include)
target_link_libraries(hexnav_executive_dds PUBLIC hexnav_executive_core hexnav_dds hexnav_options)
