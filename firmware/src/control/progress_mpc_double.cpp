// ProgressMpc<double> and its solver instance (3 states, 1 input, N = 35, three rows): compiled
// once here.
#include "airtube/firmware/solver/dual_active_set_impl.hpp"
#include "progress_mpc_impl.hpp"

namespace airtube::solver {
template class RiccatiFactorization<double, control::kProgressStates, control::kProgressInputs,
                                    kFlightHorizon>;
template class DualActiveSetSolver<double, control::kProgressStates, control::kProgressInputs,
                                   kFlightHorizon, control::kProgressRows,
                                   control::kProgressMaxActive>;
}  // namespace airtube::solver

namespace airtube::control {
template class ProgressMpc<double>;
}  // namespace airtube::control
