# The desktop plant simulator (host only).
add_library(airtube_sim STATIC
  src/nonlinear_dynamics.cpp
  src/nonlinear_plant.cpp
  src/linear_plant.cpp
  src/ground_contact.cpp
  src/state_fault.cpp
  src/wind.cpp
  src/aero.cpp
  src/plant.cpp
  src/navigation.cpp
  src/motor_spread.cpp
  src/model_comparison.cpp
)
target_include_directories(airtube_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_sim PUBLIC airtube_firmware)
airtube_strict_warnings(airtube_sim)
airtube_precompiled_headers(airtube_sim)
if(AIRTUBE_SANITIZE)
  target_compile_options(airtube_sim PRIVATE -O1)  # the plant of every flight (top CMakeLists)
endif()
