# The ESC bridge and the LCM side of the system (host only).

# --- LCM message types: generated with lcm-gen at build time into the build tree -------------
file(GLOB AIRTUBE_LCM_DEFS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lcmtypes/*.lcm)
set(AIRTUBE_LCM_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmgen)
set(AIRTUBE_LCM_HEADERS)
foreach(def ${AIRTUBE_LCM_DEFS})
  get_filename_component(stem ${def} NAME_WE)          # airtube_vehicle_state_t
  string(REGEX REPLACE "^airtube_" "" type ${stem})    # vehicle_state_t
  list(APPEND AIRTUBE_LCM_HEADERS ${AIRTUBE_LCM_GEN_DIR}/airtube/${type}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${AIRTUBE_LCM_HEADERS}
  COMMAND lcm-gen -x --cpp-std c++11 --cpp-hpath ${AIRTUBE_LCM_GEN_DIR} ${AIRTUBE_LCM_DEFS}
  DEPENDS ${AIRTUBE_LCM_DEFS}
  COMMENT "lcm-gen: airtube message types")
add_custom_target(airtube_lcmtypes_gen DEPENDS ${AIRTUBE_LCM_HEADERS})
add_library(airtube_lcmtypes INTERFACE)
target_include_directories(airtube_lcmtypes SYSTEM INTERFACE ${AIRTUBE_LCM_GEN_DIR})
target_link_libraries(airtube_lcmtypes INTERFACE PkgConfig::LCM)
add_dependencies(airtube_lcmtypes airtube_lcmtypes_gen)

# --- the ESC model (no LCM) ---------------------------------------------------------------------
add_library(airtube_hil STATIC src/esc_model.cpp)
target_include_directories(airtube_hil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_hil PUBLIC airtube_firmware)
airtube_strict_warnings(airtube_hil)

# --- the LCM side ------------------------------------------------------------------------------
add_library(airtube_lcm_bus STATIC src/signed_bus.cpp src/key_file.cpp src/flight_recorder.cpp)
target_include_directories(airtube_lcm_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_lcm_bus PUBLIC airtube_lcmtypes airtube_firmware)
airtube_strict_warnings(airtube_lcm_bus)
if(AIRTUBE_SANITIZE)
  # LCM 1.3's C++ header hands its subscription objects through the C library as void*; UBSan's
  # vptr check then reports them as having an invalid vptr in every callback. Everything else
  # (ASan and the rest of UBSan) stays on for the LCM programs.
  target_compile_options(airtube_lcm_bus PUBLIC -fno-sanitize=vptr)
endif()

# The flight computer's LCM node (a library, tested in one process over memq://) and program.
add_library(airtube_fc_node STATIC src/fc_node.cpp)
target_link_libraries(airtube_fc_node PUBLIC airtube_firmware airtube_lcm_bus)
airtube_strict_warnings(airtube_fc_node)
add_executable(airtube-fc apps/airtube_fc.cpp)
target_link_libraries(airtube-fc PRIVATE airtube_fc_node airtube_route CLI11::CLI11)
target_compile_definitions(airtube-fc PRIVATE AIRTUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
airtube_strict_warnings(airtube-fc)
airtube_light_optimisation(apps/airtube_fc.cpp)

add_executable(airtube-hil apps/airtube_hil.cpp apps/serial_bridge.cpp apps/serial_port.cpp)
target_link_libraries(airtube-hil PRIVATE airtube_hil airtube_lcm_bus airtube_route CLI11::CLI11)
target_compile_definitions(airtube-hil PRIVATE AIRTUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
airtube_strict_warnings(airtube-hil)
airtube_light_optimisation(apps/airtube_hil.cpp)

# The flight recorder: the lockstep's LCM log.
add_executable(airtube-recorder apps/airtube_recorder.cpp)
target_link_libraries(airtube-recorder PRIVATE airtube_lcm_bus CLI11::CLI11)
airtube_strict_warnings(airtube-recorder)
airtube_light_optimisation(apps/airtube_recorder.cpp)

# A fault injector for the tests: one forged far-future state.
add_executable(airtube-lcm-forge apps/airtube_lcm_forge.cpp)
target_link_libraries(airtube-lcm-forge PRIVATE airtube_lcm_bus CLI11::CLI11)
airtube_strict_warnings(airtube-lcm-forge)
airtube_light_optimisation(apps/airtube_lcm_forge.cpp)

# A fault injector for the tests: garbage on every channel.
add_executable(airtube-lcm-noise apps/airtube_lcm_noise.cpp)
target_link_libraries(airtube-lcm-noise PRIVATE airtube_lcm_bus CLI11::CLI11)
airtube_strict_warnings(airtube-lcm-noise)
airtube_light_optimisation(apps/airtube_lcm_noise.cpp)
