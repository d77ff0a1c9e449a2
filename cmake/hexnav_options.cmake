# Project-wide compile settings, applied through one INTERFACE target so every hexnav
# target gets the same warnings and sanitizers. Every setting is a $<BUILD_INTERFACE:...>: the
# installed libraries (find_package(hexnav), cmake/hexnav_install.cmake) link hexnav_options too,
# and a component built against them must not inherit hexnav's warnings or -Werror.
add_library(hexnav_options INTERFACE)
target_compile_options(hexnav_options INTERFACE
  $<BUILD_INTERFACE:$<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wnull-dereference>>)
# GCC 12 reports -Wrestrict on ordinary std::string concatenation at -O3 (a known false
# positive from libstdc++'s inlined string code); it would make every Release build fail with -Werror.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(hexnav_options INTERFACE $<BUILD_INTERFACE:$<$<COMPILE_LANGUAGE:CXX>:-Wno-restrict>>)
endif()
if(HEXNAV_WERROR)
  target_compile_options(hexnav_options INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
if(HEXNAV_ASAN AND HEXNAV_TSAN)
  message(FATAL_ERROR "HEXNAV_ASAN and HEXNAV_TSAN cannot be combined (one sanitizer runtime per process)")
endif()
# UBSan does not recover: a report is a failure (exit code, CTest sees it), not a line in a log.
if(HEXNAV_ASAN)
  target_compile_options(hexnav_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer>)
  target_link_options(hexnav_options INTERFACE $<BUILD_INTERFACE:-fsanitize=address,undefined -fno-sanitize-recover=all>)
endif()
if(HEXNAV_TSAN)
  target_compile_options(hexnav_options INTERFACE $<BUILD_INTERFACE:-fsanitize=thread -fno-omit-frame-pointer>)
  target_link_options(hexnav_options INTERFACE $<BUILD_INTERFACE:-fsanitize=thread>)
endif()

# hexnav_add_test(NAME name SOURCES ... LIBS ... LABELS ...): one Catch2 executable, cases
# registered with CTest, every case carrying LABELS (docs/architecture.md#building-and-testing
# says what each label means and which CI stage selects it).
#   unit         fast, deterministic, in one process            (every stage)
#   concurrency  runs several threads (services, lock-free queues, planner workers): TSan's selection
#   dds          uses DDS (run it inside a network namespace beside other work)
#   process      starts hexnav executables as child processes
#   long         takes minutes in an optimised build (the random-mission tier)
#   alloc        replaces malloc/operator new to count allocations: cannot run under a sanitizer,
#                whose runtime owns the allocator (the sanitizer presets exclude it)
#   web          tests/web (Node + the MCAP / Foxglove packages, headless Chromium; add_test scripts)
function(hexnav_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT HEXNAV_BUILD_TESTS)
    return()
  endif()
  if(NOT T_LABELS)
    message(FATAL_ERROR "hexnav_add_test(${T_NAME}): give LABELS (see cmake/hexnav_options.cmake)")
  endif()
  add_executable(${T_NAME} ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} Catch2::Catch2 hexnav_options)
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  catch_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "HEXNAV_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  # Catch's PROPERTIES cannot carry a list value (it splits LABELS "a;b" into two properties), so
  # the labels go in a CTest script read after the discovered cases, over the list Catch leaves
  # in ${T_NAME}_TESTS.
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_labels.cmake)
  file(WRITE ${labels_file}
    "if(${T_NAME}_TESTS)\n"
    "  set_tests_properties(\${${T_NAME}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
  foreach(label IN LISTS T_LABELS)
    set_property(GLOBAL APPEND PROPERTY HEXNAV_TESTS_${label} ${T_NAME})
  endforeach()
endfunction()

# hexnav_label_targets(label...): a target tests_<label> per label that builds just the test
# executables carrying it (and what they run), so a sanitizer stage builds only what it tests.
# Call once after every test is defined.
function(hexnav_label_targets)
  foreach(label IN LISTS ARGN)
    get_property(targets GLOBAL PROPERTY HEXNAV_TESTS_${label})
    add_custom_target(tests_${label})
    if(targets)
      add_dependencies(tests_${label} ${targets})
    endif()
  endforeach()
endfunction()
