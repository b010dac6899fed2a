#pragma once
/// @file
/// What a solve reports.

namespace airtube::solver {

enum class SolveStatus : int {
  kOptimal = 0,           ///< KKT conditions hold to the tolerances
  kIterationLimit = 1,    ///< cap reached: the iterate is dual feasible, may violate bounds
  kInfeasible = 2,        ///< the hard bounds cannot all hold (soft bounds never cause this)
  kNumericalFailure = 3,  ///< a factorisation failed or a value became non-finite
  kInvalidProblem = 4,    ///< NaN in the data, lower > upper, bad index, negative soft weight
  kWorkingSetFull = 5,    ///< more active bounds than the compile-time capacity
};

/// Short name for logs.
inline const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kOptimal:
      return "optimal";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kNumericalFailure:
      return "numerical_failure";
    case SolveStatus::kInvalidProblem:
      return "invalid_problem";
    case SolveStatus::kWorkingSetFull:
      return "working_set_full";
  }
  return "unknown";
}

/// Residuals of the KKT conditions of the returned point (absolute, in the units of each row).
template <typename Scalar>
struct KktResiduals {
  Scalar stationarity = 0;     ///< max |dL/du_k| (with costates from the dynamics)
  Scalar primal = 0;           ///< max violation of a hard bound
  Scalar dual = 0;             ///< max distance of a multiplier outside its allowed box
  Scalar complementarity = 0;  ///< max |multiplier x distance to its bound|
};

/// Statistics of one solve.
template <typename Scalar>
struct SolveInfo {
  SolveStatus status = SolveStatus::kInvalidProblem;
  int iterations = 0;         ///< Riccati direction passes (each add or drop of a bound)
  int warm_start_rows = 0;    ///< of those, responses of the warm start's working set ...
  int warm_start_passes = 0;  ///< ... computed in this many sweeps (several rows a sweep)
  int entering_rows = 0;      ///< rows moved toward their bound (each costs a response pass)
  int primal_passes = 0;      ///< full passes computing the iterate from the multipliers
  int zero_steps = 0;         ///< steps of length zero (degenerate: a row changed, z did not)
  int drops = 0;              ///< rows that left the working set (or changed held/stretched)
  int working_set_size = 0;   ///< bounds held with equality at the end
  int saturated_soft = 0;  ///< soft bounds violated (multiplier at its weight, or past it with L2)
  int active_input_bounds = 0;
  int active_state_bounds = 0;  ///< in the working set or saturated
  Scalar max_soft_violation = 0;
  KktResiduals<Scalar> kkt;
};

}  // namespace airtube::solver
