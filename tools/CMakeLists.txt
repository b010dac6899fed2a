# Host programs: studies, launchers, reports, benchmarks.
find_package(CLI11 REQUIRED)

add_executable(airtube-model-compare model_compare/main.cpp)
target_link_libraries(airtube-model-compare PRIVATE airtube_sim CLI11::CLI11)
airtube_strict_warnings(airtube-model-compare)
