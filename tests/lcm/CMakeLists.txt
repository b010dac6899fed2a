# Integration tests over LCM (UDP multicast on loopback): the three programs in lockstep.
# Under the sanitizers only the flights that feed every decoder (clean, corrupted, garbage) run
# again: the timing- and restart-tests exercise no other code and take minutes there.
if(AIRTUBE_SANITIZE)
  set(AIRTUBE_LCM_MODES lockstep corruption garbage startup_timeout)
else()
  set(AIRTUBE_LCM_MODES lockstep determinism corruption drops_latency garbage bridge_restart
      sim_restart realtime_failsafe realtime_esc_cut startup_timeout insecure loaded
      hostile_windows replay_earlier_run flood state_faults_lockstep state_realtime
      motor_stop_crash per_node_keys report_from_record standby computer_reset)
endif()
# Lockstep flights do not depend on the machine's speed (the record is part of the lockstep and
# every mode has its own channel prefix), so they run beside the other tests. Alone: the
# real-time modes (they measure latency and kill processes on the wall clock) and `loaded`
# (it saturates both cores itself). The real-time ones spend their time waiting on the wall
# clock (under a CPU-second in 9 s): label `light`, so tools/test's idle-priority background
# builds keep running beside them (see "How ./tools/test is arranged" in the README).
set(AIRTUBE_LCM_ALONE realtime_failsafe realtime_esc_cut loaded bridge_restart)
foreach(mode ${AIRTUBE_LCM_MODES})
  add_test(NAME lcm:${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_test.sh ${mode} ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  # Each a whole flight over LCM: started before the short tests (see airtube_add_test's COST).
  set_tests_properties(lcm:${mode} PROPERTIES TIMEOUT 400 COST 15)
  # `flood` loads both cores with its 20,000 messages a second, as `loaded` does.
  if(mode STREQUAL "loaded" OR mode STREQUAL "flood")
    set_tests_properties(lcm:${mode} PROPERTIES RUN_SERIAL TRUE LABELS alone)
  elseif(mode IN_LIST AIRTUBE_LCM_ALONE)
    set_tests_properties(lcm:${mode} PROPERTIES RUN_SERIAL TRUE LABELS "alone;light")
  endif()
endforeach()
foreach(program airtube-sim airtube-fc airtube-hil airtube-recorder airtube-report airtube-lcm-noise airtube-lcm-forge)
  add_test(NAME lcm:${program}_help COMMAND ${program} --help)
endforeach()
# A serial device that cannot be used is a clear error (the busy case is in pil:pil_tty).
foreach(case "missing;/dev/airtube-no-such-tty;no such device \\(is the board plugged in"
             "baud;/dev/null@12345;bad baud rate '12345' in '/dev/null@12345' \\(supported: 9600,"
             "not_a_tty;/dev/null@921600;/dev/null: not a serial device")
  list(GET case 0 name)
  list(GET case 1 device)
  list(GET case 2 expected)
  add_test(NAME lcm:airtube-hil_serial_${name}
           COMMAND airtube-hil --insecure --lcm-url memq:// --connect-timeout 0.2 --serial ${device})
  set_tests_properties(lcm:airtube-hil_serial_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expected}")
endforeach()
# Without --key-file or --insecure the flight programs refuse to start, and say why.
foreach(program airtube-sim airtube-fc airtube-hil)
  add_test(NAME lcm:${program}_needs_a_key COMMAND ${program} --lcm-url memq://)
  set_tests_properties(lcm:${program}_needs_a_key PROPERTIES
    PASS_REGULAR_EXPRESSION "no --key-file given \\(make one with tools/keygen\\), and no --insecure")
endforeach()

# Processor in the loop (needs qemu-system-arm and the cortex-m7 image, built first by tools/test).
find_program(AIRTUBE_QEMU_ARM qemu-system-arm)
if(AIRTUBE_QEMU_ARM AND NOT AIRTUBE_SANITIZE)
  add_test(NAME pil:bay_route
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_test.sh pil ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR})
  # Alone: it must finish within a minute of wall time, which it checks. `light`: the emulator
  # and the bridge take one core, so the idle-priority background builds may have the other.
  set_tests_properties(pil:bay_route PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS "alone;light")
  # The image's own safety (pil:bay_route also refuses forged states and frames): stopped
  # states (its own timer), a simulator restart (over the UART link); and the second flight
  # computer, the Cortex-M4F image (needs the cortex-m4f preset); the path-frame tube on the M7
  # image (the headwind leg flown behind schedule).
  foreach(mode pil_stale pil_sim_restart pil_m4f pil_tty pil_path_frame pil_contouring
               pil_state_faults pil_replay_earlier_run pil_flood pil_world pil_standby pil_reset)
    add_test(NAME pil:${mode}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_test.sh ${mode} ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR})
    set_tests_properties(pil:${mode} PROPERTIES TIMEOUT 300)
    # The image's own clock against wall-clock gaps: alone. (pil_path_frame too: it compares
    # with the host to the last bit, and under load its clock's failsafe once fired.)
    if(mode STREQUAL "pil_stale" OR mode STREQUAL "pil_tty" OR mode STREQUAL "pil_path_frame" OR
       mode STREQUAL "pil_contouring")
      set_tests_properties(pil:${mode} PROPERTIES RUN_SERIAL TRUE LABELS "alone;light")
    endif()
  endforeach()
endif()
