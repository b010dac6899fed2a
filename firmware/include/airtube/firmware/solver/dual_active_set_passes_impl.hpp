#pragma once
/// @file
/// The solver's Riccati passes: the iterate from the multipliers, a row's response, the response
/// to a set of multiplier changes. Included through dual_active_set_impl.hpp only.

#include "airtube/firmware/solver/dual_active_set_rows_impl.hpp"

namespace airtube::solver {

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::addMultipliersToLinearTerms(
    const Qp& qp) {
  const Scalar* lam = lambda_;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i, ++lam) ru_(i, k) += *lam;
  }
  for (int k = 1; k <= N; ++k) {
    bool any = false;  // most stages have no multiplier: no scattered stores into qx_
    for (int j = 0; j < NXB; ++j) any |= lam[j] != Scalar(0);
    if (!any) {
      lam += NXB;
      continue;
    }
    if (!any_directional_) {  // the usual case: one component a row
      for (int j = 0; j < NXB; ++j, ++lam) qx_(qp.state_bound_index[j], k) += *lam;
      continue;
    }
    const int col0 = (k - 1) * NXB;
    for (int j = 0; j < NXB; ++j, ++lam) addStateRowTerm(qp, j, col0 + j, *lam, qx_.col(k));
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::primalFromMultipliers(const Qp& qp,
                                                                                   Traj& out) {
  qx_ = qp.q_linear;
  ru_ = qp.r_linear;
  addMultipliersToLinearTerms(qp);
  factorization_.solve(qx_, ru_, &qp.c, &qp.x0, N, d_scratch_, out);
  z_exact_ = (&out == &z_);
  ++info_.primal_passes;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::directionPass(const Qp& qp, int row,
                                                                           const Scalar* r,
                                                                           bool with_working_set,
                                                                           Traj& out) {
  qx_.setZero();
  ru_.setZero();
  addLinear(qp, row, Scalar(1));
  int last = rowStage(row);
  if (with_working_set) {
    for (int i = 0; i < chol_.size(); ++i) {
      addLinear(qp, working_[i], -r[i]);
      const int stage = rowStage(working_[i]);
      if (stage > last) last = stage;
    }
  }
  factorization_.solve(qx_, ru_, nullptr, nullptr, last, d_scratch_, out);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::multiplierChangePass(
    const Qp& qp, const std::int16_t* rows, const Scalar* delta, int count, Traj& out) {
  qx_.setZero();
  ru_.setZero();
  int last = 0;
  for (int i = 0; i < count; ++i) {
    if (delta[i] == Scalar(0)) continue;
    addLinear(qp, rows[i], delta[i]);
    const int stage = rowStage(rows[i]);
    if (stage > last) last = stage;
  }
  factorization_.solve(qx_, ru_, nullptr, nullptr, last, d_scratch_, out);
}

}  // namespace airtube::solver
