// The solver at the flight controller's sizes in float (see flight_solver_double.cpp).
#include "airtube/firmware/solver/dual_active_set_impl.hpp"
#include "airtube/firmware/solver/flight_solver.hpp"

namespace airtube::solver {

template class RiccatiFactorization<float, kFlightStates, kFlightInputs, kFlightHorizon>;
template class DualActiveSetSolver<float, kFlightStates, kFlightInputs, kFlightHorizon,
                                   kFlightStateBounds, kFlightMaxActive>;

}  // namespace airtube::solver
