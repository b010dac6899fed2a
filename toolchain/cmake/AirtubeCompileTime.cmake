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
# parsed once for the target instead of in every file. Parsing <Eigen/Core> costs about 0.8 s of
# GCC per file, Catch2's header 0.6 s, and building the precompiled header 2.5-3.5 s, so it is
# used for targets with many files that include them (the firmware library is compiled in five
# builds: host, sanitizer, aarch64, Cortex-M7, Cortex-M4F). The header is included before each
# file's first line; a file must still include what it uses (the other builds and
# AIRTUBE_PRECOMPILED_HEADERS=OFF check that). A header that does not match a file's options is
# an error, not a silent slow build (-Winvalid-pch under -Werror).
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
