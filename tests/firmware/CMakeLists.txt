airtube_add_test(airtube_firmware_tests
  SOURCES
    test_mixer.cpp
    test_linear_model.cpp
    test_no_allocation.cpp
    test_route_plan.cpp
    test_path_frame.cpp
    test_progress_path.cpp
    test_path_walker.cpp
    test_sparse_products.cpp
    test_mpc_controller.cpp
    test_dshot.cpp
    test_serial_link.cpp
    test_link_edges.cpp
    test_flight_computer_app.cpp
    test_flight_core.cpp
    test_motor_monitor.cpp
    test_nav_filter.cpp
    test_sha256.cpp
    test_signed_link.cpp
  LIBS airtube_firmware airtube_alloc_counter
)
# Only fixed-size Eigen in these tests: make any Eigen heap use assert as well.
target_compile_definitions(airtube_firmware_tests PRIVATE EIGEN_NO_MALLOC)
airtube_precompiled_headers(airtube_firmware_tests WITH_CATCH)

# The QP solver: random problems against a dense reference, degenerate cases, warm starts.
# (Not in the aarch64 cross build: its template instantiations take minutes to compile twice.)
# Nor in the sanitizer build: they take ten minutes to compile instrumented, and the solver runs
# under the sanitizers anyway inside the controller, flight, application and no-allocation tests.
if(AIRTUBE_FIRMWARE_TESTS_ONLY)
  return()
endif()
# The independent KKT checker (condensing the OCP densely).
add_library(airtube_kkt_check STATIC ../support/dense_ocp.cpp solver/random_problems.cpp)
target_include_directories(airtube_kkt_check PUBLIC ../support solver)
target_link_libraries(airtube_kkt_check PUBLIC airtube_firmware)
airtube_strict_warnings(airtube_kkt_check)
if(AIRTUBE_SANITIZE)
  # Dense O(n^3) Eigen code: unoptimised it makes the sanitizer run take minutes. Optimise it
  # (still instrumented).
  target_compile_options(airtube_kkt_check PRIVATE -O2)
endif()

# The solver at the flight's sizes: the firmware library's own instance, so it is cheap to
# compile and runs under the sanitizers too (a reduced count there). Certified by the KKT
# checker only (the dense reference solver is not compiled for it).
airtube_add_test(airtube_solver_flight_tests
  SOURCES solver/test_solver_flight_size.cpp test_progress_mpc.cpp
  LIBS airtube_kkt_check airtube_alloc_counter
)
if(AIRTUBE_SANITIZE)
  return()
endif()

# ... and the dense reference solution, for the suites below.
add_library(airtube_solver_test_support STATIC ../support/dense_qp_reference.cpp
                                               ../support/dense_ocp_reference.cpp)
target_link_libraries(airtube_solver_test_support PUBLIC airtube_kkt_check)
airtube_strict_warnings(airtube_solver_test_support)

airtube_add_test(airtube_solver_tests
  SOURCES
    solver/test_solver_random.cpp
    solver/test_solver_cases.cpp
    solver/solver_instances_a.cpp
    solver/solver_instances_b.cpp
  LIBS airtube_solver_test_support airtube_alloc_counter
)
# The solver itself, which the suites run for half a minute: at the build's optimisation.
airtube_full_optimisation(solver/solver_instances_a.cpp solver/solver_instances_b.cpp)
