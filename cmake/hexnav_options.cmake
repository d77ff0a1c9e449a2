# Project-wide compile settings, applied through one INTERFACE target so every hexnav
# target gets the same warnings and sanitizers.
add_library(hexnav_options INTERFACE)
target_compile_options(hexnav_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference>)
# GCC 12 reports -Wrestrict on ordinary std::string concatenation at -O3 (a known false
# positive from libstdc++'s inlined string code); it would make every Release build fail with -Werror.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(hexnav_options INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>)
endif()
if(HEXNAV_WERROR)
  target_compile_options(hexnav_options INTERFACE -Werror)
endif()
if(HEXNAV_ASAN)
  target_compile_options(hexnav_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(hexnav_options INTERFACE -fsanitize=address,undefined)
endif()

# hexnav_add_test(NAME name SOURCES ... LIBS ...): one Catch2 executable, cases registered with CTest.
function(hexnav_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT HEXNAV_BUILD_TESTS)
    return()
  endif()
  add_executable(${T_NAME} ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Catch2::Catch2 hexnav_options)
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  catch_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "HEXNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()
