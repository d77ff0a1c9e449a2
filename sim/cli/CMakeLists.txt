# The `hexnav` command-line tool: plan, fly, mission, experiment, generate, params, command, import, export. `hexnav mission` starts
# hexnav-mission-planner, hexnav-executive and hexnav-sim from its own directory (build them too).
add_executable(hexnav
  main.cpp
  support.cpp
  planners.cpp
  report.cpp
  plan_command.cpp
  experiment_command.cpp
  experiment_grid.cpp
  experiment_readings.cpp
  experiment_sweeps.cpp
  generate_command.cpp
  fly_command.cpp
  fly_record.cpp
  mission_command.cpp
  table4.cpp
  params_command.cpp
  command_command.cpp
  credentials_command.cpp
  geo_commands.cpp
)
target_link_libraries(hexnav PRIVATE
  hexnav_mission_planner_core hexnav_mission_planner_dds hexnav_scenario_file hexnav_scengen hexnav_geoio hexnav_viz hexnav_flight hexnav_hil hexnav_dds hexnav_bridge_dds hexnav_executive_dds hexnav_executive_wire
  nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt hexnav_options)
# Where `hexnav experiment` finds the scenario library when not run from the repository root.
target_compile_definitions(hexnav PRIVATE HEXNAV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim/scenarios")
# `hexnav mission --secure` makes throw-away credentials with deploy/security/make-credentials.sh,
# found beside the services as hexnav-make-credentials (install-services.sh installs it too).
configure_file(${PROJECT_SOURCE_DIR}/deploy/security/make-credentials.sh
  ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexnav-make-credentials COPYONLY)
