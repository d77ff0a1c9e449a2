add_subdirectory(mission_planner)
add_subdirectory(executive)
add_subdirectory(bridge)
