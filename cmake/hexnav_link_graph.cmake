# hexnav_write_link_graph(FILE): writes every target of the build with the directory that defines
# it and what it links, for tests/architecture_test.cpp's dependency-direction check (no target
# under components/, common/ or idl/ links, directly or through others, a target under sim/).
# Call it at the end of the top-level CMakeLists.txt, once every target exists. The file is
# written at generate time (file(GENERATE)) so that generator expressions in link lists
# ($<LINK_ONLY:...>, $<$<CONFIG:...>:...>) are evaluated as the build evaluates them.
#
# One line per target, tab-separated:
#   NAME <tab> SOURCE_DIR relative to the source tree <tab> LINK_LIBRARIES and
#   INTERFACE_LINK_LIBRARIES, ';'-separated (names of targets, imported targets or flags)

function(_hexnav_collect_targets dir out)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    _hexnav_collect_targets("${sub}" more)
    list(APPEND targets ${more})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

function(hexnav_write_link_graph file)
  _hexnav_collect_targets("${CMAKE_SOURCE_DIR}" targets)
  set(content "")
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    # Utility targets (custom commands, idlc's generation step) link nothing.
    if(type STREQUAL "UTILITY")
      continue()
    endif()
    get_target_property(dir ${t} SOURCE_DIR)
    file(RELATIVE_PATH rel "${CMAKE_SOURCE_DIR}" "${dir}")
    if(rel STREQUAL "")
      set(rel ".")
    endif()
    string(APPEND content "${t}\t${rel}\t$<TARGET_PROPERTY:${t},LINK_LIBRARIES>;$<TARGET_PROPERTY:${t},INTERFACE_LINK_LIBRARIES>\n")
  endforeach()
  file(GENERATE OUTPUT "${file}" CONTENT "${content}")
endfunction()
