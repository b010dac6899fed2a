# Host programs: studies, launchers, reports, benchmarks.
find_package(CLI11 REQUIRED)

add_subdirectory(route)

add_executable(airtube-model-compare model_compare/main.cpp)
target_link_libraries(airtube-model-compare PRIVATE airtube_sim CLI11::CLI11)
airtube_strict_warnings(airtube-model-compare)

add_executable(airtube-bench bench/main.cpp bench/reference_path.cpp)
target_include_directories(airtube-bench PRIVATE bench)
target_link_libraries(airtube-bench PRIVATE airtube_firmware CLI11::CLI11)
airtube_strict_warnings(airtube-bench)
