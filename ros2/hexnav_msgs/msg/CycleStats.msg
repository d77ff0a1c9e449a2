# Generated from idl/cycle_stats.idl (hexnav::msg::CycleStats) by idl/cmake/ros2_types.cmake; the
# test ros2_msgs_match_idl fails when this file and the IDL differ. On DDS: keyless
# hexnav_msgs::msg::dds_::CycleStats_, XCDR1 (docs/dds.md#ros-2-names).
uint64 cycles  # ticks measured since start
uint64 overruns  # ticks whose work ran past the period (or a missed release)
float32 last_us  # us, the last tick's work
float32 p50_us  # us, over the last window (ExecutiveStatus says how many ticks)
float32 p99_us
float32 max_us  # us, since start
float32 jitter_p99_us  # us, |release - deadline| over the last window (real time only)
float32 jitter_max_us  # us, since start
