airtube_add_test(airtube_sim_tests
  SOURCES
    test_nonlinear_dynamics.cpp
    test_nonlinear_plant.cpp
    test_model_comparison.cpp
    test_wind.cpp
  LIBS airtube_sim
)
