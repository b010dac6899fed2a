# Build-time settings for code whose speed does not matter.
#
# airtube_light_optimisation(SOURCES...): the given files are compiled at -O1 in optimised host
# builds. For the programs' entry files (option parsing with CLI11, whose header-only code costs
# about 4 s a file at -O3 and nothing measurable at run time). The work of every
# program is in its libraries, which keep the build type's optimisation; so do the benchmarks.
function(airtube_light_optimisation)
  if(AIRTUBE_SANITIZE OR NOT CMAKE_BUILD_TYPE STREQUAL "Release")
    return()
  endif()
  set_source_files_properties(${ARGN} DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
                              PROPERTIES COMPILE_OPTIONS -O1)
endfunction()
