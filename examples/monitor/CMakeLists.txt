# An external component built against an installed hexnav (docs/deploy.md#building-a-component-against-hexnav):
# only find_package(hexnav) and its imported targets, nothing from hexnav's source tree.
#   cmake -S examples/monitor -B build/monitor -DCMAKE_PREFIX_PATH=/usr   # or the prefix hexnav-dev went to
#   cmake --build build/monitor && build/monitor/hexnav-monitor --domain 0
cmake_minimum_required(VERSION 3.25)
project(hexnav_monitor LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hexnav 0.1 REQUIRED)

add_executable(hexnav-monitor monitor.cpp)
target_link_libraries(hexnav-monitor PRIVATE hexnav::dds)
