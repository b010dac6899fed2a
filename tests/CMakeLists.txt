find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Catch's main, compiled once and shared by every test binary. Built here rather than taken
# from Debian because Debian's prebuilt main lacks benchmarking support. At -O0 in every build:
# it is the runner (test registry, command line, reporters), none of the tests' own work, and
# compiles in 9 s instead of 13 s at -O1 (GCC; 15 s at -O3 in the aarch64 build).
add_library(airtube_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(airtube_catch_main PUBLIC Catch2::Catch2)
target_compile_options(airtube_catch_main PRIVATE -O0)

# Counts heap allocations: replaces malloc & co. (or uses the sanitizer's hooks under ASan).
add_library(airtube_alloc_counter STATIC support/allocation_counter.cpp)
target_include_directories(airtube_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
if(AIRTUBE_SANITIZE)
  target_compile_definitions(airtube_alloc_counter PRIVATE AIRTUBE_ALLOC_COUNTER_SANITIZER_HOOKS)
endif()
airtube_strict_warnings(airtube_alloc_counter)

# airtube_add_test(NAME SOURCES... LIBS ...): one binary per component, tests discovered by Catch.
function(airtube_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:airtube_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  airtube_strict_warnings(${name})
  if(AIRTUBE_SANITIZE)
    target_compile_definitions(${name} PRIVATE AIRTUBE_SANITIZED_BUILD)
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(firmware)
if(AIRTUBE_FIRMWARE_TESTS_ONLY)
  return()  # cross build: the firmware's tests only
endif()
add_subdirectory(sim)
add_subdirectory(hil)
add_subdirectory(lcm)
add_subdirectory(tools)
