# hexnav_executive_dds: the executive's DDS adapter and service (docs/executive.md#the-dds-service-hexnav-executive):
# conversions between samples and core types, the real-time / lockstep loop, the mission
# supervisor. The hexnav-executive executable (../main.cpp) is a CLI over it.
add_library(hexnav_executive_dds
  src/conversions.cpp
  src/threat_changes.cpp
  src/input_stage.cpp
  src/input_stage_states.cpp
  src/pacer.cpp
  src/outbox.cpp
  src/loop_events.cpp
  src/supervisor.cpp
  src/run_stats.cpp
  src/service.cpp
  src/service_options.cpp
)
target_include_directories(hexnav_executive_dds PUBLIC include)
target_link_libraries(hexnav_executive_dds
  PUBLIC hexnav_executive_core hexnav_executive_wire hexnav_dds hexnav_rt hexnav_log hexnav_options Threads::Threads
  PRIVATE fmt::fmt nlohmann_json::nlohmann_json)

hexnav_add_test(NAME executive_dds_tests
  SOURCES
    test/conversions_test.cpp
    test/lockfree_test.cpp
    test/state_limits_test.cpp
    test/threat_changes_test.cpp
    test/input_stage_test.cpp
    test/input_stage_command_test.cpp
    test/pacer_test.cpp
    test/outbox_test.cpp
    test/supervisor_test.cpp
    test/run_stats_test.cpp
    test/service_test.cpp
    test/service_realtime_test.cpp
    test/service_failsafe_test.cpp
  LIBS hexnav_executive_dds nlohmann_json::nlohmann_json
  LABELS unit concurrency dds)
target_compile_definitions(executive_dds_tests PRIVATE HEXNAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # make-credentials.sh (secured cases)

# Counts heap allocations (replaces operator new and malloc for the whole executable, hence its own).
hexnav_add_test(NAME executive_dds_alloc_tests
  SOURCES test/alloc_test.cpp
  LIBS hexnav_executive_dds
  LABELS alloc dds)
target_compile_definitions(executive_dds_alloc_tests PRIVATE HEXNAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # make-credentials.sh (secured runs)
set_target_properties(executive_dds_alloc_tests PROPERTIES ENABLE_EXPORTS ON)  # -rdynamic: named frames in allocation traces
