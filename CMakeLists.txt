cmake_minimum_required(VERSION 3.25)
# The version, in one place: the VERSION file (the programs' --version, the package, the report).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/VERSION AIRTUBE_VERSION LIMIT_COUNT 1)
project(airtube VERSION ${AIRTUBE_VERSION} LANGUAGES CXX C)

# AIRTUBE_FIRMWARE_ONLY builds just the portable firmware library: used by the cross builds
# (toolchain/*.cmake), where the host-only parts (simulator, tools, LCM) must not be compiled.
option(AIRTUBE_FIRMWARE_ONLY "Build only the firmware library (cross builds)" OFF)
option(AIRTUBE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(AIRTUBE_BUILD_TESTS "Build the Catch2 tests" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/toolchain/cmake)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(AirtubeWarnings)
include(AirtubeCompileTime)
include(AirtubeInstall)

if(AIRTUBE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Eigen 3.4 (header only). Found by its CMake config on the host; the cross toolchains point
# at the same headers, which are portable.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(firmware)
# Under the sanitizers (-O0) the flights of the tests spend nearly all their time in the
# firmware library and the plant: those two are built with -O1 (ten times faster to run, a
# little slower to build); everything else stays at -O0.
if(AIRTUBE_SANITIZE)
  target_compile_options(airtube_firmware PRIVATE -O1)
endif()

# A cross build that can run its binaries (aarch64 under qemu-aarch64) also builds and runs the
# firmware's unit tests.
if(AIRTUBE_FIRMWARE_ONLY AND CMAKE_CROSSCOMPILING_EMULATOR AND AIRTUBE_BUILD_TESTS)
  set(AIRTUBE_FIRMWARE_TESTS_ONLY ON)
  enable_testing()
  add_subdirectory(tests)
endif()

if(NOT AIRTUBE_FIRMWARE_ONLY)
  # Host-only libraries. Debian's GeographicLib ships a find module, not a config file.
  list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
  find_package(GeographicLib REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)  # LCM 1.3 ships no CMake config
  # The files the programs look for (tools/cli/include/airtube/cli/data_files.hpp): in the build
  # tree, links to the checkout's; in an install, copies under share/airtube (tools/).
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/airtube)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/tools/routes ${PROJECT_BINARY_DIR}/share/airtube/routes
       SYMBOLIC)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/tools/plot_flight.py
       ${PROJECT_BINARY_DIR}/share/airtube/plot_flight.py SYMBOLIC)
  # The layers, each using only those above it in this list (tools/check-layers checks it).
  add_subdirectory(sim)
  add_subdirectory(hil)
  add_subdirectory(tools)
  # The Debian packages (CPack) and the programs' man pages.
  add_subdirectory(packaging)
  if(AIRTUBE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
endif()
