# The `hexnav` command-line tool: plan, fly, experiment, generate (mission comes with the DDS flight system).
add_executable(hexnav
  main.cpp
  support.cpp
  planners.cpp
  report.cpp
  plan_command.cpp
  experiment_command.cpp
  generate_command.cpp
  fly_command.cpp
  table4.cpp
)
target_link_libraries(hexnav PRIVATE
  hexnav_mission_planner_core hexnav_scengen hexnav_viz hexnav_flight
  nlohmann_json::nlohmann_json CLI11::CLI11 hexnav_options)
# Where `hexnav experiment` finds the scenario library when not run from the repository root.
target_compile_definitions(hexnav PRIVATE HEXNAV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim/scenarios")
