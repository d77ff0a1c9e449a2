cmake_minimum_required(VERSION 3.25)
# The IDL rules can fail: a struct without @final is refused, and an enumerator named like a
# system macro makes the generated check fail to compile; a good file passes both.
# cmake -DCXX=... -DWORK=dir -DFIXTURES=idl/test -P idl_rules_test.cmake
include(${CMAKE_CURRENT_LIST_DIR}/idl_rules.cmake)
file(MAKE_DIRECTORY ${WORK})

function(run_child fixture out_var)
  execute_process(COMMAND ${CMAKE_COMMAND} -DFILE=${FIXTURES}/${fixture} -DOUT=${WORK}/${fixture}.cpp
                          -P ${CMAKE_CURRENT_LIST_DIR}/idl_rules_one.cmake
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${out_var} "${rc};${err}" PARENT_SCOPE)
endfunction()

run_child(not_final.idl r)
list(GET r 0 rc)
if(rc EQUAL 0)
  message(FATAL_ERROR "a struct without @final was accepted")
endif()
if(NOT r MATCHES "has no @final")
  message(FATAL_ERROR "the refusal does not say why: ${r}")
endif()

foreach(case macro_name.idl good.idl)
  run_child(${case} r)
  list(GET r 0 rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${case}: the struct rule refused it: ${r}")
  endif()
  execute_process(COMMAND ${CXX} -fsyntax-only -x c++ ${WORK}/${case}.cpp RESULT_VARIABLE cc ERROR_VARIABLE cerr)
  if(case STREQUAL "macro_name.idl")
    if(cc EQUAL 0)
      message(FATAL_ERROR "an enumerator named CLOCK_REALTIME compiled: the macro check cannot fail")
    endif()
    if(NOT cerr MATCHES "CLOCK_REALTIME is also a system macro")
      message(FATAL_ERROR "the macro check does not name the enumerator: ${cerr}")
    endif()
  elseif(NOT cc EQUAL 0)
    message(FATAL_ERROR "good.idl failed the macro check: ${cerr}")
  endif()
endforeach()
message(STATUS "idl rules: not_final refused, macro_name refused, good accepted")
