# The bridge: hexnav's flight seen from outside (docs/bridge.md, docs/recording.md).
# core/ (hexnav_bridge_core): Foxglove's schemas as JSON, the Foxglove WebSocket protocol's
#   messages and frames, the Hub (channels, latched state, bounded per-client queues); no DDS, no I/O.
# dds/ (hexnav_bridge_dds): TopicTap, a read-only DDS reader of every hexnav topic (CDR as received
#   plus the decoded sample), the MCAP recorder of `hexnav mission --record`, BridgeService.
# server/ + main.cpp: hexnav-bridge, the HTTP + WebSocket server (Boost.Beast, header-only).
add_subdirectory(core)
add_subdirectory(dds)

find_package(Boost 1.74 REQUIRED)
# The page, embedded (web/index.html: plain HTML + JS, no build step).
set(_page_cpp ${CMAKE_CURRENT_BINARY_DIR}/page_html.cpp)
add_custom_command(OUTPUT ${_page_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/web/index.html -DOUT=${_page_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/web/embed_page.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/embed_page.cmake
  COMMENT "bridge: embedding web/index.html" VERBATIM)
add_executable(hexnav-bridge main.cpp server/server.cpp ${_page_cpp})
target_include_directories(hexnav-bridge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hexnav-bridge PRIVATE hexnav_bridge_dds hexnav_log Boost::headers CLI11::CLI11 hexnav_options)
# Asio's scheduler, inlined into server.cpp, trips GCC 12's -Wnull-dereference (a thread-info
# pointer Asio checks by construction); the warning stays on for every other file.
set_source_files_properties(server/server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

if(TARGET bridge_dds_tests)
  # The executable's own tests run it as a child process.
  add_dependencies(bridge_dds_tests hexnav-bridge)
  target_compile_definitions(bridge_dds_tests PRIVATE HEXNAV_BRIDGE_PATH="$<TARGET_FILE:hexnav-bridge>"
                                                      HEXNAV_SOURCE_DIR_FOR_TESTS="${CMAKE_SOURCE_DIR}")
endif()
