// ProgressMpc<float> and its solver instance: compiled once here.
#include "progress_mpc_impl.hpp"

namespace airtube::solver {
template class RiccatiFactorization<float, 3, 1, 35>;
template class DualActiveSetSolver<float, 3, 1, 35, 3, control::ProgressMpc<float>::kMaxActive>;
}  // namespace airtube::solver

namespace airtube::control {
template class ProgressMpc<float>;
}  // namespace airtube::control
