#pragma once
/// @file
/// Solver sizes shared by the solver test files, compiled once in solver_instances_{a,b}.cpp (the
/// instantiations are the slow part of building these tests, most of all under the sanitizers).

#include "airtube/firmware/solver/dual_active_set.hpp"

// Two halves, compiled in two files so that a two-core build does them side by side. Each size
// costs about 12 s of GCC time: a size is added only for what the existing ones cannot show
// (capacity 40 at 4 x 2 x 10 is every row, so it is also the size of the capacity-free tests).
#define AIRTUBE_TEST_SOLVER_SIZES_A(X) \
  X(double, 12, 4, 35, 5, 140)         \
  X(double, 2, 1, 5, 1, 5)             \
  X(double, 2, 1, 20, 1, 20)           \
  X(double, 1, 2, 8, 1, 24)            \
  X(float, 4, 2, 10, 2, 40)
#define AIRTUBE_TEST_SOLVER_SIZES_B(X) \
  X(double, 4, 2, 10, 2, 40)           \
  X(double, 6, 3, 20, 3, 60)           \
  X(double, 2, 1, 20, 3, 20)           \
  X(float, 6, 3, 20, 3, 60)
#define AIRTUBE_TEST_SOLVER_SIZES(X) AIRTUBE_TEST_SOLVER_SIZES_A(X) AIRTUBE_TEST_SOLVER_SIZES_B(X)

#define AIRTUBE_EXTERN_SOLVER(S, NX, NU, N, NXB, CAP) \
  extern template class airtube::solver::DualActiveSetSolver<S, NX, NU, N, NXB, CAP>;
AIRTUBE_TEST_SOLVER_SIZES(AIRTUBE_EXTERN_SOLVER)
#undef AIRTUBE_EXTERN_SOLVER
