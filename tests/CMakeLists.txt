# Cross-component tests: the scenario library with the planners, and the `hexnav` CLI end to end.
hexnav_add_test(NAME system_tests
  SOURCES
    scenario_library_test.cpp
    cli_test.cpp
    cli_fly_test.cpp
    cli_experiment_test.cpp
    architecture_test.cpp
  LIBS hexnav_mission_planner_core hexnav_scengen hexnav_scenario_file
  LABELS process)
add_dependencies(system_tests hexnav)
target_compile_definitions(system_tests PRIVATE HEXNAV_CLI_PATH="$<TARGET_FILE:hexnav>"
  HEXNAV_LINK_GRAPH="${CMAKE_BINARY_DIR}/link_graph.tsv")

# Closed-loop flights (hexnav fly's engine): the library and 200+ random pop-up missions.
hexnav_add_test(NAME flight_system_tests
  SOURCES flight_missions_test.cpp
  LIBS hexnav_flight hexnav_scengen hexnav_scenario_file
  LABELS long)

# Fleets flown offline: the library's fleets and a seeded random campaign of fleets.
hexnav_add_test(NAME fleet_system_tests
  SOURCES fleet_missions_test.cpp
  LIBS hexnav_flight hexnav_scenario_file
  LABELS long)

# The lockstep contract end to end in one process: the executive service over DDS flies
# hexnav fly's trajectory bit for bit (the test plays simulator and planner with sim/flight's
# parts, which the executive component may not link).
hexnav_add_test(NAME lockstep_fly_tests
  SOURCES lockstep_fly_test.cpp
  LIBS hexnav_executive_dds hexnav_flight hexnav_mission_planner_core hexnav_scenario_file
  LABELS concurrency dds)
if(TARGET lockstep_fly_tests)
  target_include_directories(lockstep_fly_tests PRIVATE ${CMAKE_SOURCE_DIR}/components/executive/dds/test)
  target_compile_definitions(lockstep_fly_tests PRIVATE HEXNAV_SOURCE_DIR_DEFAULT="${CMAKE_SOURCE_DIR}")
endif()

# deploy/security/make-credentials.sh: modes, expiry, signatures, the permissions table, idempotence.
add_test(NAME security_credentials
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/credentials_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(security_credentials PROPERTIES TIMEOUT 300 LABELS process)
# The credential attacks (docs/security.md#what-these-tests-cover): forged permissions, the
# one-CA layout and its migration, revocation that lasts, an expired CRL, modes. No DDS domain:
# every refusal is the services' start-up check (`hexnav credentials`, hexnav-executive: exit 2 before a participant).
add_test(NAME security_attacks
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/attacks_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set_tests_properties(security_attacks PROPERTIES TIMEOUT 300 LABELS process)
# Participant-index exhaustion by local strangers: what happens, exactly (DDS domain 197).
add_test(NAME security_participant_index
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/security/participant_index_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_SOURCE_DIR} 197)
set_tests_properties(security_participant_index PROPERTIES TIMEOUT 300 LABELS "dds;process")

# The Debian packages: cpack on this build, contents, unpacked into a staging root where the
# binaries run, and examples/monitor built against the staged find_package(hexnav) watching a
# mission the staged binaries fly (DDS domain 72).
add_test(NAME package_deb
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} 72)
set_tests_properties(package_deb PROPERTIES TIMEOUT 300 LABELS "dds;process")

# The DDS flight system end to end (three processes; three network-namespace hosts).
add_subdirectory(dds)
# Fast DDS (another vendor) reading and writing a mission, and the ROS 2 names.
add_subdirectory(interop)
# Recordings and the bridge checked by the MCAP and Foxglove projects' own code (Node, Chromium).
add_subdirectory(web)

# The repository stands on its own: no file points at notes outside it (docs/platform.md etc.).
add_test(NAME self_contained
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/self_contained_test.sh ${CMAKE_SOURCE_DIR})

# The generated parameter tables of docs/ against the components' tables (sim/cli/doc_tables.hpp).
hexnav_add_test(NAME params_docs_tests
  SOURCES params_docs_test.cpp
  LIBS hexnav_executive_core hexnav_executive_dds hexnav_hil hexnav_mission_planner_core hexnav_mission_planner_dds hexnav_bridge_dds
  LABELS unit)
target_include_directories(params_docs_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim/cli)

# A QGroundControl plan imported, flown and exported; the GeoJSON checked by a validator from npm
# (tests/geo: package.json and its lockfile; deploy/hexnav.sh test runs `npm ci` there).
add_test(NAME geo_plan_round_trip
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/geo/run.sh $<TARGET_FILE_DIR:hexnav> ${CMAKE_SOURCE_DIR})
set_tests_properties(geo_plan_round_trip PROPERTIES TIMEOUT 120 LABELS process SKIP_RETURN_CODE 77)
