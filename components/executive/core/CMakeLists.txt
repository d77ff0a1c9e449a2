add_library(hexnav_executive_core
  src/idwa.cpp
  src/executive.cpp
  src/executive_params.cpp
  src/executive_step.cpp
  src/state_machine.cpp
  src/state_limits.cpp
  src/threat_table.cpp
)
target_include_directories(hexnav_executive_core PUBLIC include)
target_link_libraries(hexnav_executive_core PUBLIC hexnav_common hexnav_threat_field hexnav_options)

hexnav_add_test(NAME executive_tests
  SOURCES
    test/idwa_test.cpp
    test/idwa_safety_test.cpp
    test/executive_test.cpp
    test/failsafe_test.cpp
    test/fleet_test.cpp
    test/state_machine_test.cpp
    test/threat_table_test.cpp
  LIBS hexnav_executive_core
  LABELS unit)

# Counts heap allocations (replaces operator new for the whole executable, hence its own).
hexnav_add_test(NAME executive_alloc_tests
  SOURCES test/alloc_test.cpp
  LIBS hexnav_executive_core
  LABELS alloc)
