# Build-time settings for code whose speed does not matter.
#
# airtube_light_optimisation(SOURCES...): the given files are compiled at -O1 in optimised host
# builds. For the programs' entry files (option parsing and set-up, run once) and the command-line
# library, the one file that compiles CLI11 (tools/cli: 9.9 s of GCC at -O3). The work of every
# program is in its libraries, which keep the build type's optimisation; so do the benchmarks.
function(airtube_light_optimisation)
  if(AIRTUBE_SANITIZE OR NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    return()
  endif()
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                              PROPERTIES COMPILE_OPTIONS -O1)
endfunction()

# airtube_light_optimisation_target(TARGET): every source of the target at -O1 (same builds as
# above), for the test programs: their files are Catch's assertions and the set-up of each case;
# what they exercise is in the libraries, which keep the build type's optimisation. A file whose
# own code is the work (the solver instances the solver suites run) asks for -O3 back with
# airtube_full_optimisation.
function(airtube_light_optimisation_target target)
  if(AIRTUBE_SANITIZE OR NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    return()
  endif()
  target_compile_options(${target} PRIVATE -O1)
endfunction()

# airtube_full_optimisation(SOURCES...): the given files back at -O3 in a target compiled at -O1.
function(airtube_full_optimisation)
  if(AIRTUBE_SANITIZE OR NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    return()
  endif()
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                              PROPERTIES COMPILE_OPTIONS -O3)
endfunction()

# airtube_precompiled_headers(TARGET [WITH_CATCH]): Eigen's core (and Catch2 for a test program)
# parsed once for the target instead of in every file: parsing <Eigen/Core> costs about 0.8 s of
# GCC a file, Catch2's header 0.6 s, building the precompiled header about 3 s. It pays only
# where a target has many light files. Measured in tools/test's conditions (transparent huge
# pages `always`, from scratch, host release): the firmware tests 34.8 -> 30.4 s, the plant
# library 12.6 -> 9.4 s, the plant's tests 8.8 -> 7.4 s; but the firmware library 57.5 -> 62.9
# CPU-s, so it is not used there: its heavy files (the solver instances) compile slower with the
# header mapped from its file (4 KiB pages) than parsed into a heap that huge pages back.
# The header is included before each file's first line; a file must still include what it uses
# (AIRTUBE_PRECOMPILED_HEADERS=OFF shows what one would miss). A header that does not match a file's
# options is an error, not a silent slow build (-Winvalid-pch under -Werror).
option(AIRTUBE_PRECOMPILED_HEADERS "Precompile Eigen (and Catch2) for the largest targets" ON)
function(airtube_precompiled_headers target)
  cmake_parse_arguments(ARG "WITH_CATCH" "" "" ${ARGN})
  if(NOT AIRTUBE_PRECOMPILED_HEADERS)
    return()
  endif()
  set(headers <cmath> <cstdint> <Eigen/Core>)
  if(ARG_WITH_CATCH)
    list(APPEND headers <catch2/catch.hpp>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()
