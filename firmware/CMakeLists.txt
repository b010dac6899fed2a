# The portable flight-software library: no heap, no exceptions, no RTTI, no OS.
add_library(airtube_firmware STATIC
  src/model/linear_model.cpp
  src/solver/flight_solver_instances.cpp
  src/route/route_plan.cpp
  src/esc/dshot.cpp
  src/esc/esc_commander.cpp
  src/control/mpc_controller_double.cpp
  src/control/mpc_controller_float.cpp
)
target_include_directories(airtube_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(airtube_firmware PUBLIC Eigen3::Eigen)
airtube_strict_warnings(airtube_firmware)
airtube_firmware_rules(airtube_firmware)
