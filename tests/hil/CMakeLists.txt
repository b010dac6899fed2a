airtube_add_test(airtube_hil_tests SOURCES test_esc_model.cpp LIBS airtube_hil)

# The flight computer's LCM node in one process over memq:// (no network).
airtube_add_test(airtube_fc_node_tests SOURCES test_fc_node.cpp LIBS airtube_fc_node)

# The ESC bridge's LCM node in one process over memq://.
airtube_add_test(airtube_bridge_node_tests SOURCES test_bridge_node.cpp
                 LIBS airtube_esc_bridge_node)

# Signing: the firmware's HMAC against OpenSSL's (host only), LCM signatures and SignedBus.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
airtube_add_test(airtube_signing_tests SOURCES test_signing_reference.cpp test_key_file.cpp
  test_key_ring.cpp
                 LIBS airtube_lcm_bus OpenSSL::Crypto)
target_compile_definitions(airtube_signing_tests PRIVATE
                           AIRTUBE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# The flight recorder in one process over memq:// (its logs go to the build tree).
airtube_add_test(airtube_recorder_tests SOURCES test_flight_recorder.cpp LIBS airtube_lcm_bus)
target_compile_definitions(airtube_recorder_tests PRIVATE
                           AIRTUBE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# The simulator's LCM node in one process over memq://.
airtube_add_test(airtube_sim_node_tests SOURCES test_sim_node.cpp LIBS airtube_sim_node)

# The serial bridge against the board's own core on a pseudo terminal, LCM over memq://.
airtube_add_test(airtube_serial_bridge_tests
                 SOURCES test_serial_bridge.cpp test_frame_translate.cpp test_board_link.cpp
                         test_route_handover.cpp
                 LIBS airtube_serial_bridge)
target_compile_definitions(airtube_serial_bridge_tests PRIVATE
                           AIRTUBE_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# The hot standby's command selector, on its own.
airtube_add_test(airtube_selector_tests SOURCES test_command_selector.cpp
                 LIBS airtube_command_selector)
