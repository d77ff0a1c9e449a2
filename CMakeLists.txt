cmake_minimum_required(VERSION 3.25)
# C is enabled because idlc-generated code (idl/) is C.
project(hexnav VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable (the CLI, the three services, tests, benchmarks) in build/<preset>/bin:
# `hexnav mission` finds the services beside itself.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HEXNAV_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(HEXNAV_BUILD_TESTS "Build the Catch2 test suite" ON)
option(HEXNAV_BUILD_BENCH "Build the benchmarks" ON)
option(HEXNAV_ASAN "Build with AddressSanitizer and UBSan" OFF)
option(HEXNAV_TSAN "Build with ThreadSanitizer" OFF)

include(GNUInstallDirs)
include(cmake/hexnav_options.cmake)

find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
# GeographicLib (the map frame on WGS84, common/src/geodetic.cpp): Debian 12's libgeographiclib-dev
# ships no CMake package config, only a find module under /usr/share/cmake/geographiclib and a
# pkg-config file; the find module gives GeographicLib_LIBRARIES (the library's full path).
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
if(HEXNAV_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
endif()
if(HEXNAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(components)
add_subdirectory(sim)
if(HEXNAV_BUILD_TESTS)
  add_subdirectory(tests)
  hexnav_label_targets(unit concurrency dds process long alloc)
endif()
# Cross-component benchmarks (whole flights: they link sim/, which components may not).
if(HEXNAV_BUILD_BENCH)
  add_subdirectory(tests/bench)
endif()

# Install rules, find_package(hexnav) and the Debian packages (docs/deploy.md#the-debian-package).
include(cmake/hexnav_install.cmake)

# Every target and what it links, for the dependency-direction test (tests/architecture_test.cpp).
include(cmake/hexnav_link_graph.cmake)
hexnav_write_link_graph(${CMAKE_BINARY_DIR}/link_graph.tsv)
