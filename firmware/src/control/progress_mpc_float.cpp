// ProgressMpc<float> and its solver instance: compiled once here.
#include "airtube/firmware/solver/dual_active_set_impl.hpp"
#include "progress_mpc_impl.hpp"

namespace airtube::solver {
template class RiccatiFactorization<float, control::kProgressStates, control::kProgressInputs,
                                    kFlightHorizon>;
template class DualActiveSetSolver<float, control::kProgressStates, control::kProgressInputs,
                                   kFlightHorizon, control::kProgressRows,
                                   control::kProgressMaxActive>;
}  // namespace airtube::solver

namespace airtube::control {
template class ProgressMpc<float>;
}  // namespace airtube::control
