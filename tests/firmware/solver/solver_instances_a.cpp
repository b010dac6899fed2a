#include "airtube/firmware/solver/dual_active_set_impl.hpp"
#include "solver_instances.hpp"

#define AIRTUBE_DEFINE_SOLVER(S, NX, NU, N, NXB, CAP) \
  template class airtube::solver::DualActiveSetSolver<S, NX, NU, N, NXB, CAP>;
AIRTUBE_TEST_SOLVER_SIZES_A(AIRTUBE_DEFINE_SOLVER)
