# hexnav_executive_wire: the executive's modes and reasons <-> their IDL enums. Its own small
# library so that peers of the executive (the simulator, tests) read and write those fields
# without linking the executive service.
add_library(hexnav_executive_wire src/modes.cpp)
target_include_directories(hexnav_executive_wire PUBLIC include)
target_link_libraries(hexnav_executive_wire PUBLIC hexnav_executive_core hexnav_msgs hexnav_options)
