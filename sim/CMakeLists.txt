# Simulation side: scenario generator, pictures (SVG), and the `hexnav` command-line tool.
add_subdirectory(scengen)
add_subdirectory(viz)
add_subdirectory(geoio)
add_subdirectory(flight)
add_subdirectory(hil)
add_subdirectory(cli)
