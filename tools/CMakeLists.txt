# Host programs: studies, launchers, reports, benchmarks.

find_package(nlohmann_json 3.11 REQUIRED)

add_subdirectory(cli)
add_subdirectory(route)
add_subdirectory(mission)
add_subdirectory(world)
add_subdirectory(nodes)

# The one-process flight: the study library (runner and report) and the program.
add_library(airtube_flight STATIC flight/flight.cpp flight/flight_report.cpp)
target_include_directories(airtube_flight PUBLIC flight)
if(AIRTUBE_SANITIZE)
  target_compile_options(airtube_flight PRIVATE -O1)  # the flight loop (top CMakeLists)
endif()
target_link_libraries(airtube_flight PUBLIC airtube_sim airtube_route airtube_hil
                                     PRIVATE airtube_cli nlohmann_json::nlohmann_json)
airtube_strict_warnings(airtube_flight)

# The in-process flight of a mission in a world: a library of its own (airtube-fly's main is the
# options only).
add_library(airtube_fly_mission STATIC flight/fly_mission.cpp)
target_link_libraries(airtube_fly_mission PUBLIC airtube_flight airtube_mission airtube_world)
airtube_strict_warnings(airtube_fly_mission)
airtube_light_optimisation(flight/fly_mission.cpp)

add_executable(airtube-fly flight/main.cpp)
target_link_libraries(airtube-fly PRIVATE airtube_fly_mission)
airtube_strict_warnings(airtube-fly)
airtube_light_optimisation(flight/main.cpp)

add_executable(airtube-model-compare model_compare/main.cpp)
target_link_libraries(airtube-model-compare PRIVATE airtube_sim airtube_cli)
airtube_strict_warnings(airtube-model-compare)
airtube_light_optimisation(model_compare/main.cpp)

# The benchmark measures optimised code only; the sanitizer build skips it (it is the slowest
# program to compile there and its results would mean nothing).
if(NOT AIRTUBE_SANITIZE)
  add_executable(airtube-bench bench/main.cpp bench/reference_path.cpp)
  target_include_directories(airtube-bench PRIVATE bench)
  target_link_libraries(airtube-bench PRIVATE airtube_firmware airtube_cli)
  airtube_strict_warnings(airtube-bench)
  add_executable(airtube-bench-signing bench/signing_bench.cpp)
  target_link_libraries(airtube-bench-signing PRIVATE airtube_firmware airtube_cli)
  airtube_strict_warnings(airtube-bench-signing)
  add_executable(airtube-bench-contouring bench/contouring_bench.cpp)
  target_link_libraries(airtube-bench-contouring PRIVATE airtube_firmware airtube_route
                                                         airtube_cli)
  airtube_strict_warnings(airtube-bench-contouring)
endif()

# The report of an LCM log (the same files as airtube-fly); the record's mission as a library
# of its own (tested without a flight).
add_library(airtube_recorded_mission STATIC report/recorded_mission.cpp)
target_include_directories(airtube_recorded_mission PUBLIC report)
target_link_libraries(airtube_recorded_mission PUBLIC airtube_mission airtube_lcm_bus)
airtube_strict_warnings(airtube_recorded_mission)
# The report of a log: a library of its own (airtube-report's main is the options only).
add_library(airtube_log_report STATIC report/log_report.cpp report/log_csv.cpp)
target_link_libraries(airtube_log_report PUBLIC airtube_flight airtube_recorded_mission)
airtube_strict_warnings(airtube_log_report)
airtube_light_optimisation(report/log_report.cpp)
add_executable(airtube-report report/airtube_report.cpp)
target_link_libraries(airtube-report PRIVATE airtube_log_report)
airtube_strict_warnings(airtube-report)
airtube_light_optimisation(report/airtube_report.cpp)

# The fleet's helpers (tools/fleet): routes and flights in one frame, and one log from many.
add_executable(airtube-fleet-frame fleet_apps/fleet_frame.cpp)
target_link_libraries(airtube-fleet-frame PRIVATE airtube_route airtube_cli)
target_include_directories(airtube-fleet-frame SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(airtube-fleet-frame PRIVATE ${GeographicLib_LIBRARIES})
airtube_strict_warnings(airtube-fleet-frame)
airtube_light_optimisation(fleet_apps/fleet_frame.cpp)
add_executable(airtube-log-merge fleet_apps/log_merge.cpp)
target_link_libraries(airtube-log-merge PRIVATE airtube_lcmtypes airtube_cli)
airtube_strict_warnings(airtube-log-merge)
airtube_light_optimisation(fleet_apps/log_merge.cpp)

# The installed programs and their data (`cmake --install BUILD --component programs`; the
# benchmarks and the tests' own tools stay in the build tree). They find the data from their
# own folder (cli/data_files.hpp): PREFIX/bin/../share/airtube.
airtube_install_programs(airtube-fly airtube-report airtube-model-compare airtube-fleet-frame
                         airtube-log-merge)
install(DIRECTORY routes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/airtube/routes
        COMPONENT programs)
install(DIRECTORY campaigns fleets DESTINATION ${CMAKE_INSTALL_DATADIR}/airtube COMPONENT programs)
install(PROGRAMS plot_flight.py plot_model_comparison.py DESTINATION ${CMAKE_INSTALL_DATADIR}/airtube
        COMPONENT programs)
