# Runs airtube-bench on one scenario and checks the JSON it writes: the cases, their fields,
# that the solves were optimal and certified, and the workspace sizes.
file(REMOVE ${OUT})
execute_process(COMMAND ${PROGRAM} --scenario cruise --no-scaling --rounds 1 --json ${OUT}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "airtube-bench exited with ${rc}")
endif()
file(READ ${OUT} json)
string(JSON cases LENGTH "${json}" cases)
if(NOT cases EQUAL 4)  # double/float x warm/cold
  message(FATAL_ERROR "expected 4 cases, got ${cases}")
endif()
math(EXPR last "${cases} - 1")
foreach(i RANGE ${last})
  foreach(key scenario precision start N steps median_us p90_us p99_us max_us iters_mean
              iters_max kkt_max active_state_share worst_over_period)
    string(JSON value GET "${json}" cases ${i} ${key})
  endforeach()
  string(JSON steps GET "${json}" cases ${i} steps)
  string(JSON not_optimal GET "${json}" cases ${i} not_optimal_steps)
  string(JSON deviation GET "${json}" cases ${i} max_box_deviation_m)
  # The solver's own KKT certificate of every step: measured 1.4e-13 in double and 1.1e-4 in
  # float (relative to the problem's scale); the limits leave two orders of margin.
  string(JSON precision GET "${json}" cases ${i} precision)
  string(JSON kkt GET "${json}" cases ${i} kkt_max)
  set(kkt_limit 1e-10)
  if(precision STREQUAL "float")
    set(kkt_limit 1e-2)
  endif()
  if(NOT kkt LESS kkt_limit)
    message(FATAL_ERROR "case ${i} (${precision}): kkt_max ${kkt} is not below ${kkt_limit}")
  endif()
  if(steps LESS 2000 OR NOT not_optimal EQUAL 0)
    message(FATAL_ERROR "case ${i}: ${steps} steps, ${not_optimal} not optimal")
  endif()
  if(deviation GREATER 9)
    message(FATAL_ERROR "case ${i}: left the 10 m tube (${deviation} m)")
  endif()
endforeach()
string(JSON ws GET "${json}" workspace_bytes double)
# The budget (solver DESIGN.md, "Memory"): 96 KiB until the directional rows' coefficients
# (4.2 KB of problem data) came; 100 KiB since.
if(ws GREATER 102400)
  message(FATAL_ERROR "double workspace ${ws} B is over 100 KiB")
endif()
string(JSON floor GET "${json}" unconstrained_riccati_us)
