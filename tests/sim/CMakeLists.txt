airtube_add_test(airtube_sim_tests
  SOURCES
    test_nonlinear_dynamics.cpp
    test_nonlinear_plant.cpp
    test_model_comparison.cpp
    test_wind.cpp
    test_aero.cpp
    test_navigation.cpp
    test_motor_spread.cpp
    test_ground_contact.cpp
  LIBS airtube_sim
)
airtube_precompiled_headers(airtube_sim_tests WITH_CATCH)

