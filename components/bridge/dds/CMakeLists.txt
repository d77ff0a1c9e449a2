add_library(hexnav_bridge_dds src/tap.cpp src/recorder.cpp src/cdr.cpp)
target_include_directories(hexnav_bridge_dds PUBLIC include)
target_link_libraries(hexnav_bridge_dds PUBLIC hexnav_dds hexnav_mcap hexnav_options)
