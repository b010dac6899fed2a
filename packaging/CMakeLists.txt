# The Debian packages of the host build (docs/install.md "The Debian packages"):
#   airtube      the programs and LCM nodes, their data (routes, campaigns, fleets, plotting
#                scripts), the Java message types for lcm-spy, a man page for every program;
#   airtube-dev  the firmware library with its headers, CMake package and pkg-config file, and
#                the LCM message types (definitions and generated C++ headers).
# `cpack -G DEB --config BUILD/CPackConfig.cmake` writes airtube_VERSION_ARCH.deb and
# airtube-dev_VERSION_ARCH.deb; the runtime dependencies come from dpkg-shlibdeps.

# The packages install under /usr; the man pages print the defaults as installed there (a
# `cmake --install` elsewhere finds its data beside its programs, as the pages' FILES say).
set(AIRTUBE_PACKAGE_PREFIX /usr)

# --- man pages: help2man from each installed program's --help and --version ----------------------
find_program(AIRTUBE_HELP2MAN help2man)
find_program(AIRTUBE_GZIP gzip)
get_property(airtube_programs GLOBAL PROPERTY AIRTUBE_INSTALLED_PROGRAMS)
set(AIRTUBE_MAN_DIR ${CMAKE_CURRENT_BINARY_DIR}/man1)
if(AIRTUBE_HELP2MAN AND AIRTUBE_GZIP)
  set(airtube_man_pages "")
  foreach(program ${airtube_programs})
    set(page ${AIRTUBE_MAN_DIR}/${program}.1.gz)
    add_custom_command(
      OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}> -DPAGE=${page}
              -DHELP2MAN=${AIRTUBE_HELP2MAN} -DGZIP=${AIRTUBE_GZIP}
              -DINCLUDE=${CMAKE_CURRENT_SOURCE_DIR}/man/common.h2m
              -DDATA_DIR=${AIRTUBE_PACKAGE_PREFIX}/${CMAKE_INSTALL_DATADIR}/airtube
              -P ${CMAKE_CURRENT_SOURCE_DIR}/man_page.cmake
      DEPENDS ${program} ${CMAKE_CURRENT_SOURCE_DIR}/man_page.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/man/common.h2m
      COMMENT "help2man: ${program}.1")
    list(APPEND airtube_man_pages ${page})
  endforeach()
  add_custom_target(airtube_man_pages ALL DEPENDS ${airtube_man_pages})
  install(FILES ${airtube_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT programs)
else()
  message(STATUS "no help2man or gzip: the programs' man pages are not built (tools/setup installs "
                 "help2man)")
endif()

# --- each package's /usr/share/doc: the copyright and a changelog in Debian's format ----------------
string(TIMESTAMP AIRTUBE_PACKAGE_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)  # SOURCE_DATE_EPOCH if set
set(AIRTUBE_PACKAGE_MAINTAINER "airtube developers <airtube@example.org>"
    CACHE STRING "The Maintainer of the Debian packages (Name <address>): set yours to publish them")
configure_file(debian/changelog.in ${CMAKE_CURRENT_BINARY_DIR}/changelog @ONLY)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
  COMMAND ${AIRTUBE_GZIP} -9n -c ${CMAKE_CURRENT_BINARY_DIR}/changelog > changelog.gz
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "gzip: the packages' Debian changelog")
add_custom_target(airtube_package_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
foreach(package_component airtube:programs airtube-dev:firmware)
  string(REPLACE ":" ";" pair ${package_component})
  list(GET pair 0 package)
  list(GET pair 1 component)
  install(FILES debian/copyright ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${package} COMPONENT ${component})
endforeach()

# --- CPack: one package per group ----------------------------------------------------------------
set(CPACK_PACKAGE_NAME airtube)
set(CPACK_PACKAGE_VENDOR "the airtube developers")
set(CPACK_PACKAGE_CONTACT "${AIRTUBE_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX ${AIRTUBE_PACKAGE_PREFIX})
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ONE_PER_GROUP)
set(CPACK_COMPONENTS_ALL programs firmware lcmtypes)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME airtube)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# The libraries' packages come from dpkg-shlibdeps (LCM, GeographicLib; toml++ and CLI11 are
# compiled in from their headers, so no runtime package of theirs is needed); the plots every
# flight draws by default need Python's matplotlib.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "liblcm-bin")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "liblcm-java")
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
   "model-predictive flight control of a passenger quadcopter in a tube
airtube flies an 800 kg quadcopter along a route inside a virtual tube with
model-predictive control, spending as little rotor force as it can. This
package holds the one-process flight (airtube-fly), the LCM nodes of a
distributed flight (airtube-sim, airtube-fc, airtube-hil, airtube-recorder),
the report of a flight record (airtube-report), the fleet helpers, the
shipped routes, campaigns and fleets, the plotting scripts and the Java
message types for lcm-spy.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME airtube-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4)")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "liblcm-dev")
set(CPACK_DEBIAN_DEV_DESCRIPTION
   "airtube's flight software as a library: MPC, QP solver, flight core
The portable flight-software library of airtube (no heap, no exceptions,
fixed-size Eigen): the vehicle model, the route plan, the model-predictive
controllers and their Riccati-based dual active-set QP solver, the flight
core with its failsafe ladder, the serial link and its signing. With its
headers, a CMake package (find_package(airtube)) and a pkg-config file
(airtube-firmware), and the LCM message types of the distributed flight.")

include(CPack)
cpack_add_component_group(runtime DISPLAY_NAME "airtube")
cpack_add_component_group(dev DISPLAY_NAME "airtube-dev")
cpack_add_component(programs GROUP runtime)
cpack_add_component(firmware GROUP dev)
cpack_add_component(lcmtypes GROUP dev)
