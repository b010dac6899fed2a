# Every host program's command line: CLI11 compiled once (command_line.hpp says why). Host only.
add_library(airtube_cli STATIC src/command_line.cpp src/data_files.cpp)
target_include_directories(airtube_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Every program's --version, and the version a report names: the firmware's version header.
target_link_libraries(airtube_cli PRIVATE CLI11::CLI11 airtube_firmware)
airtube_strict_warnings(airtube_cli)
airtube_light_optimisation(src/command_line.cpp)  # parsing runs once a process
