# The `hexnav` command-line tool: plan, experiment, generate (fly and mission come later).
add_executable(hexnav
  main.cpp
  support.cpp
  planners.cpp
  report.cpp
  plan_command.cpp
  experiment_command.cpp
  generate_command.cpp
)
target_link_libraries(hexnav PRIVATE
  hexnav_mission_planner_core hexnav_scengen hexnav_viz
  nlohmann_json::nlohmann_json CLI11::CLI11 hexnav_options)
# Where `hexnav experiment` finds the scenario library when not run from the repository root.
target_compile_definitions(hexnav PRIVATE HEXNAV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim/scenarios")
