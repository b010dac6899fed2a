# airtube-fly with a 3 s state gap at t = 60 s: the flight computer goes to the open-loop
# descent on its own clock, flies the returning states down with the closed-loop descent,
# lands and disarms; the flight is not completed, and nothing moves after the disarm.
execute_process(COMMAND ${PROGRAM} --route ${ROUTE} --out ${OUT} --no-plots --quiet
                        --stale-from 60 --stale-gap 3
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "airtube-fly failed (${rc}): ${err}")
endif()
file(READ ${OUT}/report.json report)
string(JSON completed GET "${report}" completed)
string(JSON rung GET "${report}" max_rung)
string(JSON moved GET "${report}" after_landing max_distance_m)
string(JSON height GET "${report}" after_landing max_height_m)
if(completed OR NOT rung STREQUAL "open-loop descent" OR moved GREATER 0.5 OR height GREATER 0.5)
  message(FATAL_ERROR "expected a failsafe landing: completed ${completed}, rung ${rung}, "
                      "moved ${moved} m, height ${height} m")
endif()
message(STATUS "stale gap: highest rung ${rung}, landed and disarmed")
