// Compiles the solver at the flight controller's sizes (12 states, 4 inputs, N = 35, five
// bounded states: position and roll/pitch) in double, so that every build of the firmware
// library, the cross builds included, compiles and reports stack use for it. The float instance
// is in flight_solver_float.cpp: one precision a file, so that a two-core build does them side
// by side (each is the slowest file of the library).
#include "airtube/firmware/solver/dual_active_set_impl.hpp"
#include "airtube/firmware/solver/flight_solver.hpp"

namespace airtube::solver {

template class RiccatiFactorization<double, kFlightStates, kFlightInputs, kFlightHorizon>;
template class DualActiveSetSolver<double, kFlightStates, kFlightInputs, kFlightHorizon,
                                   kFlightStateBounds, kFlightMaxActive>;

}  // namespace airtube::solver
