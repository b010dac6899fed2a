// The solver at the flight controller's sizes in float (see flight_solver_double.cpp).
#include "airtube/firmware/solver/flight_solver.hpp"

namespace airtube::solver {

template class RiccatiFactorization<float, 12, 4, 35>;
template class DualActiveSetSolver<float, 12, 4, 35, 5, kFlightMaxActive>;

}  // namespace airtube::solver
