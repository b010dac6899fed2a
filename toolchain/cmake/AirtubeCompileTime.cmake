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
