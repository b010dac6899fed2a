# Integration tests over LCM (UDP multicast on loopback): the three programs in lockstep.
foreach(mode lockstep determinism corruption drops_latency garbage bridge_restart sim_restart realtime_failsafe startup_timeout)
  add_test(NAME lcm:${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_test.sh ${mode} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(lcm:${mode} PROPERTIES TIMEOUT 400)
endforeach()
foreach(program airtube-sim airtube-fc airtube-hil airtube-report airtube-lcm-noise)
  add_test(NAME lcm:${program}_help COMMAND ${program} --help)
endforeach()

# Processor in the loop (needs qemu-system-arm and the cortex-m7 image, built first by tools/test).
find_program(AIRTUBE_QEMU_ARM qemu-system-arm)
if(AIRTUBE_QEMU_ARM)
  add_test(NAME pil:short_route
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_test.sh pil ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(pil:short_route PROPERTIES TIMEOUT 300)
endif()
