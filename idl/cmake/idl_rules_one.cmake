cmake_minimum_required(VERSION 3.25)
# cmake -DFILE=x.idl -DOUT=check.cpp -P idl_rules_one.cmake: the rules on one file (for the test).
include(${CMAKE_CURRENT_LIST_DIR}/idl_rules.cmake)
hexnav_check_idl_rules("${FILE}" ${OUT} n)
