# Host programs: studies, launchers, reports, benchmarks.
find_package(CLI11 REQUIRED)

add_subdirectory(route)

add_executable(airtube-model-compare model_compare/main.cpp)
target_link_libraries(airtube-model-compare PRIVATE airtube_sim CLI11::CLI11)
airtube_strict_warnings(airtube-model-compare)

# The benchmark measures optimised code only; the sanitizer build skips it (it is the slowest
# program to compile there and its results would mean nothing).
if(NOT AIRTUBE_SANITIZE)
  add_executable(airtube-bench bench/main.cpp bench/reference_path.cpp)
  target_include_directories(airtube-bench PRIVATE bench)
  target_link_libraries(airtube-bench PRIVATE airtube_firmware CLI11::CLI11)
  airtube_strict_warnings(airtube-bench)
endif()
