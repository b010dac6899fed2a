#pragma once
/// @file
/// The solver's view of the problem row by row: a row's bounds, weights and value, its
/// working-set target and multiplier box, the problem check and the scan for the most violated
/// row. Included through dual_active_set_impl.hpp only.

#include <cmath>

#include "airtube/firmware/solver/dual_active_set.hpp"

namespace airtube::solver {

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::lower(const Qp& qp,
                                                                            int row) const {
  return isInputRow(row) ? qp.u_lower(row % NU, row / NU)
                         : qp.x_lower((row - kInputRows) % NXB, (row - kInputRows) / NXB);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::upper(const Qp& qp,
                                                                            int row) const {
  return isInputRow(row) ? qp.u_upper(row % NU, row / NU)
                         : qp.x_upper((row - kInputRows) % NXB, (row - kInputRows) / NXB);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::softWeight(const Qp& qp,
                                                                                 int row) const {
  return isInputRow(row) ? Inf::infinity()
                         : qp.x_soft_weight((row - kInputRows) % NXB, (row - kInputRows) / NXB);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::quadraticWeight(
    const Qp& qp, int row) const {
  if (isInputRow(row) || !std::isfinite(softWeight(qp, row))) return Scalar(0);
  return qp.x_soft_quadratic[(row - kInputRows) % NXB];
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::value(const Qp& qp,
                                                                            const Traj& t,
                                                                            int row) {
  if (isInputRow(row)) return t.u(row % NU, row / NU);
  const int s = row - kInputRows;
  return stateRowValue(qp, s % NXB, s, t.x.col(1 + s / NXB));
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::addLinear(const Qp& qp, int row,
                                                                              Scalar coeff) {
  if (isInputRow(row)) {
    ru_(row % NU, row / NU) += coeff;
  } else {
    const int s = row - kInputRows;
    addStateRowTerm(qp, s % NXB, s, coeff, qx_.col(1 + s / NXB));
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
template <typename Visit>
inline void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::forEachRowTerm(const Qp& qp,
                                                                                   int j, int col,
                                                                                   Visit visit) {
  if (!qp.isDirectionalRow(j)) {
    visit(qp.state_bound_index[j], Scalar(1));
    return;
  }
  visit(qp.state_bound_index[j], qp.x_row_coeff(0, col));
  for (int t = 1; t < kMaxRowTerms; ++t) {
    const int i = qp.state_row_extra_index[j][t - 1];
    if (i >= 0) visit(i, qp.x_row_coeff(t, col));
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
template <typename Col>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::stateRowValue(const Qp& qp,
                                                                                    int j, int col,
                                                                                    const Col& x) {
  if (!qp.isDirectionalRow(j)) return x(qp.state_bound_index[j]);
  Scalar v = 0;
  forEachRowTerm(qp, j, col, [&](int i, Scalar g) { v += g * x(i); });
  return v;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
template <typename Col>
inline void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::addStateRowTerm(const Qp& qp,
                                                                                    int j, int col,
                                                                                    Scalar coeff,
                                                                                    Col x) {
  if (!qp.isDirectionalRow(j)) {
    x(qp.state_bound_index[j]) += coeff;
    return;
  }
  forEachRowTerm(qp, j, col, [&](int i, Scalar g) { x(i) += coeff * g; });
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::workingTarget(const Qp& qp,
                                                                                    int row) const {
  switch (status_[row]) {
    case RowStatus::kUpper:
      return upper(qp, row);
    case RowStatus::kStretchedUpper:
      return upper(qp, row) - softWeight(qp, row) / quadraticWeight(qp, row);
    case RowStatus::kStretchedLower:
      return lower(qp, row) + softWeight(qp, row) / quadraticWeight(qp, row);
    default:
      return lower(qp, row);
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::workingDiagonal(
    const Qp& qp, int row) const {
  return isStretched(status_[row]) ? Scalar(1) / quadraticWeight(qp, row) : Scalar(0);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::multiplierBox(
    const Qp& qp, int row, Scalar& lo_box, Scalar& hi_box) const {
  const Scalar w = softWeight(qp, row);
  const RowStatus st = status_[row];
  if (isStretched(st)) {
    lo_box = st == RowStatus::kStretchedUpper ? w : -Inf::infinity();
    hi_box = st == RowStatus::kStretchedUpper ? Inf::infinity() : -w;
    return;
  }
  const bool equality = lower(qp, row) == upper(qp, row);
  lo_box = (st == RowStatus::kUpper && !equality) ? Scalar(0) : -w;
  hi_box = (st == RowStatus::kLower && !equality) ? Scalar(0) : w;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::validate(const Qp& qp) {
  any_directional_ = false;
  if (!allFiniteQuick(qp.x0) || !allFiniteQuick(qp.c) || !allFiniteQuick(qp.q_linear) ||
      !allFiniteQuick(qp.r_linear)) {
    return false;
  }
  for (int j = 0; j < NXB; ++j) {
    if (qp.state_bound_index[j] < 0 || qp.state_bound_index[j] >= NX) return false;
    const Scalar w2 = qp.x_soft_quadratic[j];
    if (!(w2 >= Scalar(0)) || !std::isfinite(w2)) return false;  // NaN fails the first
    if (!qp.isDirectionalRow(j)) continue;
    any_directional_ = true;
    for (int t = 0; t + 1 < kMaxRowTerms; ++t) {
      const int i = qp.state_row_extra_index[j][t];
      if (i < -1 || i >= NX) return false;
    }
    for (int k = 0; k < N; ++k) {
      if (!qp.x_row_coeff.col(k * NXB + j).allFinite()) return false;
    }
  }
  // The bounds and soft weights are checked row by row where solve reads them (step 1).
  return true;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
int DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::mostViolatedRow(
    const Qp& qp, const SolverSettings<Scalar>& settings, Scalar& sigma,
    BoundViolation& violation) const {
  int p = -1;
  Scalar worst = 0, worst_sigma = 0;
  Scalar hard_violation = 0, soft_violation = 0;
  const Scalar tol = settings.feasibility_tol;
  // One row: its value, bounds and status; keeps the worst violation of a bound that should
  // hold (inactive rows) or of a saturation that no longer holds (saturated rows). An inactive
  // row outside its bounds is judged without a branch on its data: at most one of its two
  // violations can pass its threshold (lower <= upper was checked at the start).
  auto check = [&](int row, Scalar v, Scalar lo, Scalar hi, bool hard) {
    const RowStatus st = status_[row];
    const Scalar above = v - hi, below = lo - v;
    const Scalar outside = above > below ? above : below;
    // Nearly every row: inactive and inside its bounds, so neither a candidate nor a violation
    // (NaN fails the comparison and takes the full path).
    if (outside <= Scalar(0) && st == RowStatus::kInactive) return;
    Scalar& kind_violation = hard ? hard_violation : soft_violation;
    kind_violation = outside > kind_violation ? outside : kind_violation;
    const Scalar above_tol = tol * (1 + std::abs(hi)), below_tol = tol * (1 + std::abs(lo));
    Scalar viol = 0, dir = 0;
    if (st == RowStatus::kInactive) {
      const bool up = above > above_tol, down = below > below_tol;
      viol = up ? above : (down ? below : Scalar(0));
      dir = up ? Scalar(1) : Scalar(-1);
    } else if (st == RowStatus::kSaturatedUpper) {
      if (-above > above_tol) {
        viol = -above;
        dir = -1;
      }
    } else if (st == RowStatus::kSaturatedLower) {
      if (-below > below_tol) {
        viol = -below;
        dir = 1;
      }
    }
    if (viol > worst) {
      worst = viol;
      p = row;
      worst_sigma = dir;
    }
  };
  int row = 0;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i, ++row) {
      check(row, z_.u(i, k), qp.u_lower(i, k), qp.u_upper(i, k), true);
    }
  }
  for (int k = 1; k <= N; ++k) {
    if (!any_directional_) {
      for (int j = 0; j < NXB; ++j, ++row) {
        check(row, z_.x(qp.state_bound_index[j], k), qp.x_lower(j, k - 1), qp.x_upper(j, k - 1),
              qp.x_soft_weight(j, k - 1) == Inf::infinity());
      }
      continue;
    }
    const int col0 = (k - 1) * NXB;
    for (int j = 0; j < NXB; ++j, ++row) {
      check(row, stateRowValue(qp, j, col0 + j, z_.x.col(k)), qp.x_lower(j, k - 1),
            qp.x_upper(j, k - 1), qp.x_soft_weight(j, k - 1) == Inf::infinity());
    }
  }
  if (p >= 0) sigma = worst_sigma;
  violation.hard = hard_violation;
  violation.soft = soft_violation;
  return p;
}

}  // namespace airtube::solver
