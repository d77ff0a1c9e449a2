# Install rules and the Debian packages (docs/deploy.md#the-debian-package). Two components:
#
#   runtime -> package `hexnav`:     the CLI and the three services (bin), their systemd units
#                                    (lib/systemd/system), /etc/hexnav/{hexnav.env,cyclonedds.xml}
#                                    (conffiles), the Cyclone configs, the scenario library and the
#                                    docs (share), and a postinst that creates the `hexnav` user
#   dev     -> package `hexnav-dev`: the message types (hexnav::msgs, the idlc-generated headers
#                                    in include/hexnav/msgs), the C++ DDS layer (hexnav::dds) and the
#                                    world model it converts missions to (hexnav::common), as static
#                                    libraries with a CMake package config: find_package(hexnav)
#
# `cmake --install build/release` runs the same rules (prefix /usr/local unless --prefix);
# `cpack --config build/release/CPackConfig.cmake` builds both .deb files from a built tree.
# /etc/hexnav is absolute whatever the prefix: the units read their settings from there.
include(CMakePackageConfigHelpers)

set(HEXNAV_INSTALL_CONFDIR /etc/hexnav CACHE PATH "Where the services' settings install (absolute: the units name it)")
set(HEXNAV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hexnav)

# What `deploy/hexnav.sh run` builds and the runtime package ships: no tests, no benchmarks.
set(HEXNAV_PROGRAMS hexnav hexnav-mission-planner hexnav-executive hexnav-sim hexnav-bridge)
add_custom_target(hexnav_programs)
add_dependencies(hexnav_programs ${HEXNAV_PROGRAMS})

# ---- runtime --------------------------------------------------------------------------------
install(TARGETS ${HEXNAV_PROGRAMS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# `hexnav mission --secure` finds it beside itself (sim/cli/CMakeLists.txt).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/deploy/security/make-credentials.sh DESTINATION ${CMAKE_INSTALL_BINDIR}
  RENAME hexnav-make-credentials COMPONENT runtime)

# The unit files of deploy/systemd/ name install-services.sh's paths (/usr/local/bin, and the
# scenarios in /etc/hexnav/scenarios); the installed copies name this install's: the binaries in
# PREFIX/bin and the library in PREFIX/share/hexnav/scenarios. Rewritten at install time, when the
# prefix is known (cmake --install --prefix, or cpack's /usr).
set(_units hexnav-mission-planner.service hexnav-executive.service hexnav-sim@.service hexnav-bridge.service)
install(CODE "
  set(_bindir \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  set(_scen \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/hexnav/scenarios\")
  set(_tmp \"${CMAKE_BINARY_DIR}/install-units\")
  file(MAKE_DIRECTORY \"\${_tmp}\")
  foreach(_u ${_units})
    file(READ \"${PROJECT_SOURCE_DIR}/deploy/systemd/\${_u}\" _text)
    string(REPLACE \"/usr/local/bin/\" \"\${_bindir}/\" _text \"\${_text}\")
    string(REPLACE \"/etc/hexnav/scenarios/\" \"\${_scen}/\" _text \"\${_text}\")
    file(WRITE \"\${_tmp}/\${_u}\" \"\${_text}\")
    file(INSTALL \"\${_tmp}/\${_u}\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
  endforeach()
" COMPONENT runtime)

# Settings (conffiles in the package: dpkg keeps local edits on upgrade). cyclonedds.xml is the
# loopback config, right for a single host; multi-host: docs/deploy.md.
install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/hexnav.env DESTINATION ${HEXNAV_INSTALL_CONFDIR} COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml DESTINATION ${HEXNAV_INSTALL_CONFDIR}
  RENAME cyclonedds.xml COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-loopback.xml ${PROJECT_SOURCE_DIR}/deploy/cyclonedds-multihost.xml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/hexnav COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hexnav/scenarios
  COMPONENT runtime FILES_MATCHING PATTERN "*.yaml" PATTERN "*.plan" PATTERN "*.md")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT runtime)

# ---- dev ------------------------------------------------------------------------------------
# hexnav_options is in the set because the libraries link it; everything it carries is
# $<BUILD_INTERFACE:...> (cmake/hexnav_options.cmake), so hexnav::options is empty outside.
set_target_properties(hexnav_options PROPERTIES EXPORT_NAME options)
install(TARGETS hexnav_msgs hexnav_dds hexnav_common hexnav_scenario_file hexnav_options EXPORT hexnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(FILES ${HEXNAV_MSGS_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hexnav/msgs COMPONENT dev)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/dds/include/ ${PROJECT_SOURCE_DIR}/common/include/
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
# The IDL itself, for a component that generates its own mapping (another language, Fast DDS).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hexnav/idl COMPONENT dev
  FILES_MATCHING PATTERN "*.idl" PATTERN "test" EXCLUDE PATTERN "dds" EXCLUDE PATTERN "cmake" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/hexnav-dev/examples COMPONENT dev)
install(EXPORT hexnavTargets NAMESPACE hexnav:: DESTINATION ${HEXNAV_INSTALL_CMAKEDIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hexnavConfig.cmake.in
  ${CMAKE_BINARY_DIR}/hexnavConfig.cmake INSTALL_DESTINATION ${HEXNAV_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hexnavConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hexnavConfig.cmake ${CMAKE_BINARY_DIR}/hexnavConfigVersion.cmake
  DESTINATION ${HEXNAV_INSTALL_CMAKEDIR} COMPONENT dev)

# ---- the Debian packages (CPack) ------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME hexnav)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "hexnav maintainers <hexnav@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "UAV path planning and flight services over Cyclone DDS (ICACO + IDWA)")
# Absolute destinations (/etc/hexnav) go under the staging root, not onto the packaging host.
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME hexnav)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION misc)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "hexnav flight services: mission planner, executive, HIL simulator and the hexnav CLI
 hexnav-mission-planner (ICACO global paths), hexnav-executive (IDWA at 10 Hz) and
 hexnav-sim (hardware-in-the-loop simulator) as systemd services over Cyclone DDS,
 and the hexnav command-line tool (plan, fly, mission, experiment).")
# The shared libraries the binaries link (libddsc0debian, which also carries the DDS Security
# plugins the services load at run time, yaml-cpp, fmt, spdlog, FCL, OpenSSL) from dpkg-shlibdeps;
# openssl for hexnav-make-credentials, passwd for the postinst's useradd.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "libddsc0debian (>= 0.10), openssl, passwd")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/deploy/debian/conffiles
  ${PROJECT_SOURCE_DIR}/deploy/debian/postinst
  ${PROJECT_SOURCE_DIR}/deploy/debian/prerm
  ${PROJECT_SOURCE_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)

set(CPACK_DEBIAN_DEV_PACKAGE_NAME hexnav-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEV_DESCRIPTION "hexnav message types and C++ DDS layer (development files)
 The DDS types of the hexnav flight system (idlc-generated C headers and library),
 the C++ layer over Cyclone DDS (topics, QoS profiles, RAII entities) and the world
 model it uses, as static libraries with a CMake package: find_package(hexnav) gives
 hexnav::msgs, hexnav::dds and hexnav::common.")
# What hexnavConfig.cmake's find_dependency calls find, and what the static libraries link.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "cyclonedds-dev (>= 0.10), libyaml-cpp-dev, libgeographiclib-dev, libssl-dev, cmake (>= 3.25)")
include(CPack)
