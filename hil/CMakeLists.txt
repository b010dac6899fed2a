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
# Installed where LCM users look for them (`--component lcmtypes`): the definitions for lcm-gen
# in share/airtube/lcmtypes, the generated C++ headers as <airtube/heartbeat_t.hpp> and so on.
install(FILES ${AIRTUBE_LCM_DEFS} DESTINATION ${CMAKE_INSTALL_DATADIR}/airtube/lcmtypes
        COMPONENT lcmtypes)
install(FILES ${AIRTUBE_LCM_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/airtube
        COMPONENT lcmtypes)

# --- the same types for Java: lcm-spy decodes our channels with them (tools/spy) -------------
# lcm-gen -j writes airtube/*.java; javac against the packaged lcm.jar; one jar in the build tree.
find_package(Java 11 COMPONENTS Development QUIET)
find_file(AIRTUBE_LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(Java_FOUND AND AIRTUBE_LCM_JAR)
  set(AIRTUBE_LCM_JAVA_DIR ${CMAKE_CURRENT_BINARY_DIR}/lcmjava)
  set(AIRTUBE_SPY_CHECK_DIR ${CMAKE_CURRENT_BINARY_DIR}/spycheck)
  set(AIRTUBE_LCM_TYPES_JAR ${CMAKE_BINARY_DIR}/airtube_lcmtypes.jar)
  set(AIRTUBE_SPY_CHECK_JAR ${CMAKE_BINARY_DIR}/airtube_spy_check.jar)
  add_custom_command(
    OUTPUT ${AIRTUBE_LCM_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${AIRTUBE_LCM_JAVA_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${AIRTUBE_LCM_JAVA_DIR}/src ${AIRTUBE_LCM_JAVA_DIR}/classes
    COMMAND lcm-gen -j --jpath ${AIRTUBE_LCM_JAVA_DIR}/src ${AIRTUBE_LCM_DEFS}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${AIRTUBE_LCM_JAR}
            -d ${AIRTUBE_LCM_JAVA_DIR}/classes ${AIRTUBE_LCM_JAVA_DIR}/src/airtube/*.java
    COMMAND ${Java_JAR_EXECUTABLE} cf ${AIRTUBE_LCM_TYPES_JAR} -C ${AIRTUBE_LCM_JAVA_DIR}/classes .
    DEPENDS ${AIRTUBE_LCM_DEFS}
    COMMENT "lcm-gen -j + javac: airtube_lcmtypes.jar (the message types for lcm-spy)")
  # The spy's test harness (tests/tools/spy/AirtubeSpyCheck.java): lists what lcm-spy decoded.
  set(AIRTUBE_SPY_CHECK_SRC ${PROJECT_SOURCE_DIR}/tests/tools/spy/AirtubeSpyCheck.java)
  add_custom_command(
    OUTPUT ${AIRTUBE_SPY_CHECK_JAR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${AIRTUBE_SPY_CHECK_DIR}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${AIRTUBE_LCM_JAR}
            -d ${AIRTUBE_SPY_CHECK_DIR} ${AIRTUBE_SPY_CHECK_SRC}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${AIRTUBE_SPY_CHECK_JAR} -C ${AIRTUBE_SPY_CHECK_DIR} .
    DEPENDS ${AIRTUBE_SPY_CHECK_SRC}
    COMMENT "javac: airtube_spy_check.jar (lcm-spy's test harness)")
  add_custom_target(airtube_lcmtypes_java ALL DEPENDS ${AIRTUBE_LCM_TYPES_JAR} ${AIRTUBE_SPY_CHECK_JAR})
  set(AIRTUBE_HAVE_JAVA_TYPES ON PARENT_SCOPE)
  # The jar beside Debian's lcm.jar, for lcm-spy on a bench PC (docs/lcm.md "lcm-spy").
  # Debian's Java policy: the jar named with its version, and a link without it.
  install(FILES ${AIRTUBE_LCM_TYPES_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/java
          RENAME airtube-lcmtypes-${PROJECT_VERSION}.jar COMPONENT programs)
  file(CREATE_LINK airtube-lcmtypes-${PROJECT_VERSION}.jar
       ${CMAKE_CURRENT_BINARY_DIR}/airtube-lcmtypes.jar SYMBOLIC)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/airtube-lcmtypes.jar
          DESTINATION ${CMAKE_INSTALL_DATADIR}/java COMPONENT programs)
else()
  message(STATUS "no JDK or /usr/share/java/lcm.jar: the Java message types for lcm-spy are not built "
                 "(tools/setup installs default-jdk-headless and liblcm-java)")
endif()

# --- the ESC model (no LCM) ---------------------------------------------------------------------
add_library(airtube_hil STATIC src/esc_model.cpp src/diagnostic.cpp)
target_include_directories(airtube_hil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_hil PUBLIC airtube_firmware)
airtube_strict_warnings(airtube_hil)

# --- the LCM side ------------------------------------------------------------------------------
add_library(airtube_lcm_bus STATIC src/signed_bus.cpp src/key_file.cpp src/key_ring.cpp
            src/flight_recorder.cpp)
target_include_directories(airtube_lcm_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_lcm_bus PUBLIC airtube_lcmtypes airtube_hil airtube_firmware)
airtube_strict_warnings(airtube_lcm_bus)
if(AIRTUBE_SANITIZE)
  # LCM 1.3's C++ header hands its subscription objects through the C library as void*; UBSan's
  # vptr check then reports them as having an invalid vptr in every callback. Everything else
  # (ASan and the rest of UBSan) stays on for the LCM programs.
  target_compile_options(airtube_lcm_bus PUBLIC -fno-sanitize=vptr)
endif()

# The flight computer's LCM node (tested in one process over memq://).
add_library(airtube_fc_node STATIC src/fc_node.cpp)
target_link_libraries(airtube_fc_node PUBLIC airtube_firmware airtube_lcm_bus)
airtube_strict_warnings(airtube_fc_node)

# The simulator's LCM node: sim's plant, wind and navigation on the bus (header only).
add_library(airtube_sim_node INTERFACE)
target_link_libraries(airtube_sim_node INTERFACE airtube_sim airtube_lcm_bus)

# Which of two flight computers commands the ESCs (the hot standby's selector).
add_library(airtube_command_selector STATIC src/command_selector.cpp)
target_link_libraries(airtube_command_selector PUBLIC airtube_lcm_bus)
airtube_strict_warnings(airtube_command_selector)

# The ESC bridge's LCM node (header only: esc_bridge_node.hpp), with the selector it consults.
add_library(airtube_esc_bridge_node INTERFACE)
target_link_libraries(airtube_esc_bridge_node INTERFACE airtube_hil airtube_lcm_bus
                      airtube_command_selector)

# The serial bridge: a board's link (socket, emulator bulk link or tty), the route hand-over,
# frames <-> LCM.
add_library(airtube_serial_bridge STATIC src/serial_bridge.cpp src/board_link.cpp
            src/serial_port.cpp src/frame_translate.cpp src/route_handover.cpp)
target_link_libraries(airtube_serial_bridge PUBLIC airtube_esc_bridge_node)
airtube_strict_warnings(airtube_serial_bridge)

# The rogue publisher of the tests (airtube-lcm-forge): forged, replayed and flooding messages.
add_library(airtube_lcm_forger STATIC src/lcm_forger.cpp)
target_link_libraries(airtube_lcm_forger PUBLIC airtube_lcm_bus)
airtube_strict_warnings(airtube_lcm_forger)

