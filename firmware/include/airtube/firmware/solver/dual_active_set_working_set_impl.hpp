#pragma once
/// @file
/// The solver's working set: a row leaves, a row changes between held and stretched, the
/// refinement of the working set's multipliers. Included through dual_active_set_impl.hpp only.

#include <cmath>

#include "airtube/firmware/solver/dual_active_set_passes_impl.hpp"

namespace airtube::solver {

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::changeStretch(const Qp& qp,
                                                                           int position,
                                                                           RowStatus new_status) {
  const int row = working_[position];
  const int n = chol_.size();
  Scalar column[std::size_t{MaxActive}];
  chol_.productColumn(position, column);  // column of M + D in the current order
  const RowStatus old_status = status_[row];
  const Scalar old_diagonal = workingDiagonal(qp, row);
  chol_.remove(position);
  for (int i = position; i + 1 < n; ++i) working_[i] = working_[i + 1];
  int idx = 0;
  for (int r = 0; r < n; ++r) {
    if (r != position) vec_m_[idx++] = column[r];
  }
  chol_.forwardSolve(vec_m_);
  Scalar l_squared = 0;
  for (int i = 0; i + 1 < n; ++i) l_squared += vec_m_[i] * vec_m_[i];
  status_[row] = new_status;
  Scalar schur = column[position] - old_diagonal + workingDiagonal(qp, row) - l_squared;
  if (!(schur > Scalar(0))) {  // held at the bound it would be dependent: stay stretched
    status_[row] = old_status;
    schur = column[position] - l_squared;
  }
  working_[n - 1] = static_cast<std::int16_t>(row);
  // Always room: the row was removed above.
  static_cast<void>(chol_.append(vec_m_, std::sqrt(schur)));
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::removeFromWorkingSet(
    int position, RowStatus new_status, Scalar new_lambda) {
  const int row = working_[position];
  chol_.remove(position);
  for (int i = position; i < chol_.size(); ++i) working_[i] = working_[i + 1];
  status_[row] = new_status;
  lambda_[row] = new_lambda;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::refine(
    const Qp& qp, const SolverSettings<Scalar>& settings) {
  const int nw = chol_.size();
  const bool moved = !z_exact_;
  if (moved) primalFromMultipliers(qp, z_);  // else nothing has moved since
  if (nw == 0) return moved;
  bool off_bound = false;
  for (int i = 0; i < nw; ++i) {
    const int row = working_[i];
    const Scalar bound = workingTarget(qp, row);
    vec_r_[i] = value(qp, z_, row) - bound - workingDiagonal(qp, row) * lambda_[row];
    if (std::abs(vec_r_[i]) > settings.feasibility_tol * (1 + std::abs(bound))) off_bound = true;
  }
  if (!off_bound) return moved;
  chol_.forwardSolve(vec_r_);
  chol_.backwardSolve(vec_r_);
  for (int i = 0; i < nw; ++i) {
    const int row = working_[i];
    Scalar lo_box, hi_box;
    multiplierBox(qp, row, lo_box, hi_box);
    Scalar lam = lambda_[row] + vec_r_[i];
    lam = lam < lo_box ? lo_box : (lam > hi_box ? hi_box : lam);
    lambda_[row] = lam;
  }
  primalFromMultipliers(qp, z_);
  return true;
}

}  // namespace airtube::solver
