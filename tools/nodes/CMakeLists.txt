# The LCM processes of a distributed flight and their fault injectors: each a main over a library
# of hil/ (the nodes) and the command line and route files of tools/.

add_executable(airtube-sim airtube_sim.cpp)
target_link_libraries(airtube-sim PRIVATE airtube_sim_node airtube_route airtube_world)
airtube_strict_warnings(airtube-sim)
airtube_light_optimisation(airtube_sim.cpp)

add_executable(airtube-fc airtube_fc.cpp)
# airtube_sim: the navigation grades' documented latencies (navigation.hpp), defined once.
target_link_libraries(airtube-fc PRIVATE airtube_fc_node airtube_mission airtube_sim)
airtube_strict_warnings(airtube-fc)
airtube_light_optimisation(airtube_fc.cpp)

add_executable(airtube-hil airtube_hil.cpp)
target_link_libraries(airtube-hil PRIVATE airtube_serial_bridge airtube_mission airtube_world)
airtube_strict_warnings(airtube-hil)
airtube_light_optimisation(airtube_hil.cpp)

# The flight recorder: the lockstep's LCM log.
add_executable(airtube-recorder airtube_recorder.cpp)
target_link_libraries(airtube-recorder PRIVATE airtube_lcm_bus airtube_cli)
airtube_strict_warnings(airtube-recorder)
airtube_light_optimisation(airtube_recorder.cpp)

# Fault injectors for the tests: forged, replayed and flooding messages; garbage on every channel.
add_executable(airtube-lcm-forge airtube_lcm_forge.cpp)
target_link_libraries(airtube-lcm-forge PRIVATE airtube_lcm_forger airtube_cli)
airtube_strict_warnings(airtube-lcm-forge)
airtube_light_optimisation(airtube_lcm_forge.cpp)

add_executable(airtube-lcm-noise airtube_lcm_noise.cpp)
target_link_libraries(airtube-lcm-noise PRIVATE airtube_lcm_bus airtube_cli)
airtube_strict_warnings(airtube-lcm-noise)
airtube_light_optimisation(airtube_lcm_noise.cpp)

# The LCM nodes of a flight, installed with the programs (tools/CMakeLists.txt).
airtube_install_programs(airtube-sim airtube-fc airtube-hil airtube-recorder)
