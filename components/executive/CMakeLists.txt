# Executive: the onboard flight logic (IDWA, key-node sequencing, modes). core/ is pure
# algorithm over common/ (FCL through hexnav_threat_field); the DDS adapter and the real-time
# service come with the DDS flight system.
add_subdirectory(core)
if(HEXNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# The DDS adapter and the hexnav-executive service.
add_subdirectory(dds)
