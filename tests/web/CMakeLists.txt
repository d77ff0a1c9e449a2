# Code nobody at hexnav wrote checks hexnav's recordings, bridge and page (docs/recording.md#tests,
# docs/bridge.md#tests): Node's test runner with @mcap/core, @foxglove/omgidl-*, @foxglove/ws-protocol,
# @foxglove/schemas, ajv, and headless Chromium through playwright-core (tests/web/package-lock.json;
# `npm ci --prefix tests/web`, which deploy/hexnav.sh test runs). Each on its own DDS domain.
# Without node_modules a test skips (77) and says why.
foreach(t hexnav hexnav-mission-planner hexnav-executive hexnav-sim hexnav-bridge)
  if(NOT TARGET ${t})
    return()
  endif()
endforeach()
add_test(NAME web_mcap_recording
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh mcap ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR} 150)
set_tests_properties(web_mcap_recording PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "web;dds;process")
add_test(NAME web_bridge_foxglove
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh bridge ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR} 151)
set_tests_properties(web_bridge_foxglove PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "web;dds;process")
# The page in headless Chromium; the screenshots land in the build tree (web-page.png, web-page-end.png).
add_test(NAME web_bridge_page
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh page ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR} 152)
set_tests_properties(web_bridge_page PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "web;dds;process"
  ENVIRONMENT "HEXNAV_SCREENSHOT=${CMAKE_BINARY_DIR}/web-page.png")
# Secured: hexnav-bridge as the observer role beside a secured mission (credentials made for the test).
# hexnav_bench_bridge_feed (tests/bench/bridge_feed.cpp) is the writer the observer must be refused.
add_executable(hexnav_bench_bridge_feed ${CMAKE_SOURCE_DIR}/tests/bench/bridge_feed.cpp)
target_link_libraries(hexnav_bench_bridge_feed PRIVATE hexnav_dds hexnav_options)
add_test(NAME web_bridge_secured
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh secured ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR} 153)
set_tests_properties(web_bridge_secured PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "web;dds;process")
