# Command-line programs: --help works, bad options fail, outputs are written.
add_test(NAME tools:model_compare_help COMMAND airtube-model-compare --help)
add_test(NAME tools:model_compare_rejects_bad_option
         COMMAND airtube-model-compare --peak-deg 95)
set_tests_properties(tools:model_compare_rejects_bad_option PROPERTIES WILL_FAIL TRUE)
add_test(NAME tools:model_compare_writes_csv
         COMMAND ${CMAKE_COMMAND}
                 -DPROGRAM=$<TARGET_FILE:airtube-model-compare>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/model_compare
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_model_compare.cmake)

if(TARGET airtube-bench)
add_test(NAME tools:bench_help COMMAND airtube-bench --help)
add_test(NAME tools:bench_rejects_unknown_scenario COMMAND airtube-bench --scenario nope)
set_tests_properties(tools:bench_rejects_unknown_scenario PROPERTIES WILL_FAIL TRUE)
add_test(NAME tools:bench_writes_json
         COMMAND ${CMAKE_COMMAND}
                 -DPROGRAM=$<TARGET_FILE:airtube-bench>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench.cmake)
endif()

airtube_add_test(airtube_route_tests SOURCES test_route.cpp LIBS airtube_route)
target_compile_definitions(airtube_route_tests PRIVATE AIRTUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(airtube_route_tests SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(airtube_route_tests PRIVATE ${GeographicLib_LIBRARIES})

airtube_add_test(airtube_cli_tests SOURCES test_command_line.cpp LIBS airtube_cli)

# The whole flights, the longest tests of both ctest runs (under the sanitizers 1-12 s each):
# started first.
airtube_add_test(airtube_flight_tests SOURCES test_flight.cpp LIBS airtube_flight COST 20)
target_compile_definitions(airtube_flight_tests PRIVATE AIRTUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           AIRTUBE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(airtube_flight_tests PRIVATE nlohmann_json::nlohmann_json)

# airtube-fly: help, bad input, and a whole run folder with plots.
add_test(NAME tools:fly_help COMMAND airtube-fly --help)
add_test(NAME tools:fly_rejects_bad_plant COMMAND airtube-fly --plant wooden --no-plots)
set_tests_properties(tools:fly_rejects_bad_plant PROPERTIES WILL_FAIL TRUE)
add_test(NAME tools:fly_reports_bad_route_file
         COMMAND ${CMAKE_COMMAND}
                 -DPROGRAM=$<TARGET_FILE:airtube-fly>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fly_bad_route
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fly_bad_route.cmake)
add_test(NAME tools:fly_writes_run_folder
         COMMAND ${CMAKE_COMMAND}
                 -DPROGRAM=$<TARGET_FILE:airtube-fly>
                 -DROUTE=${PROJECT_SOURCE_DIR}/tools/routes/short_test.toml
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fly_run
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fly_run.cmake)

# Strong wind from eight directions on the two-leg route, 5 m tube: every flight lands at every
# stop, ends disarmed, and nothing moves after the disarm (the script exits 1 otherwise).
# Release only: under the sanitizers its eight flights take over two minutes and exercise no
# code the sanitizer build's flight tests do not.
if(NOT AIRTUBE_SANITIZE)
add_test(NAME tools:wind_campaign_two_legs
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/wind-campaign
                 --route ${PROJECT_SOURCE_DIR}/tools/routes/short_two_legs.toml --speeds 15
                 --directions 8 --out ${CMAKE_CURRENT_BINARY_DIR}/wind_campaign
                 --program $<TARGET_FILE:airtube-fly>)
# The same winds on vehicles as built (mass, inertia, motor thrust and lag drawn per run).
add_test(NAME tools:wind_campaign_spread
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/wind-campaign
                 --route ${PROJECT_SOURCE_DIR}/tools/routes/short_two_legs.toml --speeds 15
                 --directions 8 --spread --out ${CMAKE_CURRENT_BINARY_DIR}/wind_campaign_spread
                 --program $<TARGET_FILE:airtube-fly>)
# A Monte Carlo campaign on GNU parallel (tools/campaign): passes, replays run by run, repeats.
add_test(NAME tools:campaign_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/campaign)
endif()
# The same tool on Slurm: a single-node cluster started by the test (root), a 20-run job array,
# the report equal to GNU parallel's (skipped, exit 77, when not root).
if(NOT AIRTUBE_SANITIZE)
  add_test(NAME tools:campaign_slurm
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/campaign_slurm)
  set_tests_properties(tools:campaign_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400)
endif()
# The fleet (tools/fleet): the shipped fleet flown with every vehicle's programs spread over
# three network namespaces joined by a bridge (root; skipped, exit 77, otherwise); a plan that
# cannot be solved names the vehicles, the place and the time; a bad fleet file its line.
if(NOT AIRTUBE_SANITIZE)
  add_test(NAME tools:fleet_netns
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fleet_netns_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/fleet_netns)
  set_tests_properties(tools:fleet_netns PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE LABELS alone)
  add_test(NAME tools:fleet_plan_errors
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fleet_plan_test.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/fleet_plan)
endif()
add_test(NAME tools:fleet_help COMMAND ${PROJECT_SOURCE_DIR}/tools/fleet --help)
add_test(NAME tools:campaign_help COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/campaign --help)
add_test(NAME tools:wind_campaign_help COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/wind-campaign --help)
# A state gap injected mid-flight: the in-process flight goes to the descent, lands, disarms.
add_test(NAME tools:fly_stale_gap_lands
         COMMAND ${CMAKE_COMMAND}
                 -DPROGRAM=$<TARGET_FILE:airtube-fly>
                 -DROUTE=${PROJECT_SOURCE_DIR}/tools/routes/short_test.toml
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fly_stale
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fly_stale.cmake)

# lcm-spy with our types (tools/spy): a short flight under Xvfb, every channel decoded, a
# screenshot in the build tree (needs the Java types: a JDK and liblcm-java).
if(AIRTUBE_HAVE_JAVA_TYPES AND NOT AIRTUBE_SANITIZE)
  add_test(NAME tools:spy_decodes_channels
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/spy_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(tools:spy_decodes_channels PROPERTIES TIMEOUT 120)
endif()

# The long tests of this folder start before the short ones (see airtube_add_test's COST):
# defined last, without a cost a clean clone's ctest starts them last, and the run ends on them
# (the Slurm campaign waits 30 s on its scheduler; under the sanitizers each flight here takes
# 1-3 s).
foreach(test tools:campaign_slurm tools:campaign_parallel tools:spy_decodes_channels
             tools:wind_campaign_two_legs tools:wind_campaign_spread tools:fly_writes_run_folder
             tools:fly_stale_gap_lands tools:model_compare_writes_csv tools:bench_writes_json)
  if(TEST ${test})
    set_tests_properties(${test} PROPERTIES COST 10)
  endif()
endforeach()
# tools/keygen's file rules (mode 600 from the first byte, no writing through links, atomic
# replacement).
add_test(NAME tools:keygen_file_rules
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/keygen_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/keygen)
# The layers look down (tools/check-layers), and the checker names planted upward edges.
add_test(NAME tools:check_layers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/check_layers)
# The mission: its record, its command-line overrides, and the report's reading of it.
airtube_add_test(airtube_mission_tests SOURCES test_mission.cpp LIBS airtube_recorded_mission)
target_compile_definitions(airtube_mission_tests PRIVATE AIRTUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           AIRTUBE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# One port allocation: leases, and two campaigns and a fleet side by side on one machine.
add_test(NAME tools:lcm_ports
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_ports_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lcm_ports)
set_tests_properties(tools:lcm_ports PROPERTIES TIMEOUT 300 COST 15)
# The world: its options, their checks, and each flight kind's refusals.
airtube_add_test(airtube_world_tests SOURCES test_world.cpp LIBS airtube_world)
# One options file (--options-file) for every flight kind.
add_test(NAME tools:options_file
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/options_file_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/options_file)
# The one launcher: its refusals, and the in-process kind's pass-through.
add_test(NAME tools:launch
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/launch)
add_test(NAME tools:launch_help COMMAND ${PROJECT_SOURCE_DIR}/tools/launch --help)
# The documentation's tests read the release build's programs (the sanitizer build has no
# benchmarks), and the tour flies from the checkout: release build only.
if(NOT AIRTUBE_SANITIZE)
# The documentation: links, programs, the README's length, no issue numbers or outside paths
# (tools/check-docs); the options reference equal to every program's --help
# (tools/options-reference); and both checkers failing on planted defects.
add_test(NAME docs:check
         COMMAND ${PROJECT_SOURCE_DIR}/tools/check-docs --bin-dir ${PROJECT_BINARY_DIR})
add_test(NAME docs:options_reference
         COMMAND ${PROJECT_SOURCE_DIR}/tools/options-reference --check
                 --bin-dir ${PROJECT_BINARY_DIR})
# Tests and tools signal the processes they started (the launcher's `pids` file), never processes
# found by a name pattern: no kill by a name pattern in any script or program (the documentation may
# name them). The pattern is split so that this line does not match itself.
# (git grep exits 1 when nothing matches, 2 on an error: only 1 passes.)
add_test(NAME tools:no_kill_by_name
         COMMAND sh -c "git -C \"$0\" grep -nE 'p[k]ill|k[i]llall' -- . ':!*.md'; [ $? -eq 1 ]"
                 ${PROJECT_SOURCE_DIR})
# Every program's --version prints its name and the VERSION file's version.
add_test(NAME docs:versions
         COMMAND ${PROJECT_SOURCE_DIR}/tools/options-reference --versions
                 --bin-dir ${PROJECT_BINARY_DIR})
add_test(NAME docs:checkers_catch_defects
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/docs)
# The README's quick tour runs and prints what the README says (it flies the short route three
# ways and a 12-run campaign, so after the other tests; alone: PIL and the campaign's two jobs).
add_test(NAME docs:readme_tour
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_tour_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs:readme_tour PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE LABELS alone)
# The coding standard's static checks (docs/coding-standard.md) at zero findings, each finding
# failing with its file and line: clang-tidy over firmware/ and hil/ (two processes, hence two
# processors for ctest's schedule), cppcheck over firmware/, clang-format over every C++ file;
# and each check failing on a planted defect.
add_test(NAME static:clang_tidy
         COMMAND ${PROJECT_SOURCE_DIR}/tools/static-analysis --tidy --jobs 2
                 --build-dir ${PROJECT_BINARY_DIR})
# ./tools/test runs it as a background job at idle priority (label `background`).
set_tests_properties(static:clang_tidy PROPERTIES PROCESSORS 2 TIMEOUT 600 LABELS background)
add_test(NAME static:cppcheck COMMAND ${PROJECT_SOURCE_DIR}/tools/static-analysis --cppcheck)
add_test(NAME static:clang_format COMMAND ${PROJECT_SOURCE_DIR}/tools/static-analysis --format)
add_test(NAME static:checkers_catch_defects
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/static_analysis_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/static_analysis)
# tools/m7-bench's phases, memory map and budget check on a made-up flight (the budget's own
# check: a step planted over its phase's budget fails it by phase and step). The memory map reads
# the cortex-m7 image, which ./tools/test cross-builds first.
add_test(NAME tools:m7_bench_budget
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/m7_bench_budget_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/m7_bench_budget)
# tools/coverage's branch counts and its --min-branches bar on one firmware file compiled with
# --coverage (the tool itself runs on demand: its build takes minutes).
add_test(NAME tools:coverage_counts
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/coverage_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/coverage)
# The mutation campaign's list still fits the code (tools/mutants runs on demand).
add_test(NAME tools:mutants_list
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mutants_list_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/mutants_list)
add_test(NAME docs:run_folder_reference
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_folder_doc_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/run_folder_doc)
endif()
