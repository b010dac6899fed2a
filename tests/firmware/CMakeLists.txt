airtube_add_test(airtube_firmware_tests
  SOURCES
    test_mixer.cpp
    test_linear_model.cpp
    test_no_allocation.cpp
  LIBS airtube_firmware airtube_alloc_counter
)
