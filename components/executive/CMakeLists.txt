# Executive: the onboard flight logic (IDWA, key-node sequencing, modes). core/ is pure
# algorithm over common/ (FCL through hexnav_threat_field); dds/ is its DDS adapter and the
# real-time / lockstep service loop; main.cpp is the hexnav-executive service. Its benchmark
# (hexnav_bench_executive) flies whole missions and lives in tests/bench.
find_package(fmt REQUIRED)
add_subdirectory(core)
# The wire enums (modes, reasons), then the DDS adapter and the hexnav-executive service.
add_subdirectory(wire)
add_subdirectory(dds)

add_executable(hexnav-executive main.cpp)
target_link_libraries(hexnav-executive PRIVATE hexnav_executive_dds hexnav_log CLI11::CLI11 fmt::fmt hexnav_options)

# The service's options: every flag's range edges against ServiceOptions::validate(), and the
# hexnav-executive executable's answers to bad values and --help (it exits before any DDS).
hexnav_add_test(NAME executive_options_tests
  SOURCES test/service_options_test.cpp
  LIBS hexnav_executive_dds CLI11::CLI11
  LABELS unit process)
if(TARGET executive_options_tests)
  target_compile_definitions(executive_options_tests PRIVATE HEXNAV_EXECUTIVE_PATH="$<TARGET_FILE:hexnav-executive>")
  add_dependencies(executive_options_tests hexnav-executive)
endif()
