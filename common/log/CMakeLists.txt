# hexnav_log: spdlog for every hexnav process, with levels, timestamps and a systemd-friendly
# sink (hexnav/log/log.hpp). Not for real-time threads.
find_package(spdlog REQUIRED)
add_library(hexnav_log src/log.cpp)
target_include_directories(hexnav_log PUBLIC include)
target_link_libraries(hexnav_log PUBLIC spdlog::spdlog hexnav_common hexnav_options PRIVATE CLI11::CLI11)

hexnav_add_test(NAME log_tests
  SOURCES test/log_test.cpp
  LIBS hexnav_log
  LABELS unit)
