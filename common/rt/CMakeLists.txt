# hexnav_rt: what every periodic loop of hexnav shares (the executive's real-time loop, the
# simulator's real-time clock, the reports): the monotonic clock and absolute-deadline sleeps,
# PeriodicDeadline with its overrun policy, latency histograms and sliding windows, one percentile
# rule, and the SCHED_FIFO / mlockall requests. No DDS; nothing here allocates once constructed.
add_library(hexnav_rt src/realtime.cpp src/periodic.cpp src/histogram.cpp src/percentiles.cpp)
target_include_directories(hexnav_rt PUBLIC include)
target_link_libraries(hexnav_rt PUBLIC hexnav_options Threads::Threads)

hexnav_add_test(NAME rt_tests
  SOURCES test/periodic_test.cpp test/histogram_test.cpp
  LIBS hexnav_rt
  LABELS unit)
