// ProgressMpc<double> and its solver instance (3 states, 1 input, N = 35, three rows): compiled
// once here.
#include "progress_mpc_impl.hpp"

namespace airtube::solver {
template class RiccatiFactorization<double, 3, 1, 35>;
template class DualActiveSetSolver<double, 3, 1, 35, 3, control::ProgressMpc<double>::kMaxActive>;
}  // namespace airtube::solver

namespace airtube::control {
template class ProgressMpc<double>;
}  // namespace airtube::control
