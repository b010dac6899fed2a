find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Catch's main (the runner: test registry, command line, reporters; none of the tests' own
# work). On the host it is Debian's prebuilt libCatch2WithMain: compiling catch.hpp's main
# costs 9-16 s of GCC in every build (clang about as much in the sanitizer build) and no test
# uses Catch's benchmarks, the one thing that library leaves out. The cross builds compile it
# (Debian's is for the host's architecture), at -O0: it is only the runner.
if(CMAKE_CROSSCOMPILING)
  add_library(airtube_catch_main STATIC support/catch_main.cpp)
  target_link_libraries(airtube_catch_main PUBLIC Catch2::Catch2)
  target_compile_options(airtube_catch_main PRIVATE -O0)
else()
  add_library(airtube_catch_main INTERFACE)
  target_link_libraries(airtube_catch_main INTERFACE Catch2::Catch2WithMain)
endif()

# Counts heap allocations: replaces malloc & co. (or uses the sanitizer's hooks under ASan).
add_library(airtube_alloc_counter STATIC support/allocation_counter.cpp)
target_include_directories(airtube_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
if(AIRTUBE_SANITIZE)
  target_compile_definitions(airtube_alloc_counter PRIVATE AIRTUBE_ALLOC_COUNTER_SANITIZER_HOOKS)
endif()
airtube_strict_warnings(airtube_alloc_counter)

# airtube_add_test(NAME SOURCES... LIBS ... [COST C]): one binary per component, tests discovered
# by Catch. COST: ctest starts tests of a higher cost first (its cost data from earlier runs
# does that too, but a clean clone has none), so that a long test does not end a -j2 run alone.
function(airtube_add_test name)
  cmake_parse_arguments(ARG "" "COST" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE airtube_catch_main Catch2::Catch2 ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  airtube_strict_warnings(${name})
  airtube_light_optimisation_target(${name})
  if(AIRTUBE_SANITIZE)
    target_compile_definitions(${name} PRIVATE AIRTUBE_SANITIZED_BUILD)
  endif()
  set(properties "")
  if(ARG_COST)
    set(properties PROPERTIES COST ${ARG_COST})
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" DISCOVERY_TIMEOUT 60 ${properties})
endfunction()

add_subdirectory(firmware)
if(AIRTUBE_FIRMWARE_TESTS_ONLY)
  # cross build: the firmware's tests only, and the installed package used from outside the
  # tree (docs/install.md), run under the build's emulator
  add_test(NAME package:cross_consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/cross_consumer_test.sh
                   ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package-work
                   ${CMAKE_TOOLCHAIN_FILE} ${CMAKE_CROSSCOMPILING_EMULATOR})
  return()
endif()
add_subdirectory(sim)
add_subdirectory(hil)
add_subdirectory(lcm)
add_subdirectory(tools)
add_subdirectory(package)
