#pragma once
/// @file
/// How a solve ends: the returned point recomputed exactly (or zeroed after a failure) and its
/// KKT report (primal and dual feasibility, complementarity, stationarity with the costates).
/// Included through dual_active_set_impl.hpp only.

#include <cmath>

#include "airtube/firmware/solver/dual_active_set_warm_start_impl.hpp"

namespace airtube::solver {

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
SolveStatus DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::finish(
    const Qp& qp, SolveStatus status, const BoundViolation* scanned) {
  info_.status = status;
  if (status == SolveStatus::kInvalidProblem || !factored_) {
    clearWarmStart();
    for (int row = 0; row < kRows; ++row) lambda_[row] = Scalar(0);
    sanitizeOnFailure();
    return status;
  }
  // The incremental updates drift; the returned point is recomputed exactly from the
  // multipliers, which also makes it consistent with the dynamics.
  if (!z_exact_) {
    primalFromMultipliers(qp, z_);
    scanned = nullptr;  // z was recomputed: the last scan saw another one
  }
  if (!allFiniteQuick(z_.x) || !allFiniteQuick(z_.u)) {
    info_.status = SolveStatus::kNumericalFailure;
    clearWarmStart();
    sanitizeOnFailure();
    return info_.status;
  }
  BoundViolation rescanned;
  if (scanned == nullptr) {  // the rarer endings (a cap, infeasible): scan the returned z
    // Only the violations are wanted here, not which row is the worst.
    Scalar unused_sigma = 0;
    static_cast<void>(mostViolatedRow(qp, Settings{}, unused_sigma, rescanned));
    scanned = &rescanned;
  }
  computeKkt(qp, *scanned);
  info_.working_set_size = chol_.size();
  if (status == SolveStatus::kOptimal) learnShiftPreference();
  have_previous_ = false;
  return info_.status;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::sanitizeOnFailure() {
  // Never hand out NaN: the caller sees the status and falls back; the numbers are zeros.
  z_.x.setZero();
  z_.u.setZero();
  info_.working_set_size = 0;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::computeKkt(
    const Qp& qp, const BoundViolation& scanned) {
  KktResiduals<Scalar> kkt;
  // Primal feasibility from the scan of this z; the rest only where a multiplier is (few rows).
  kkt.primal = scanned.hard > 0 ? scanned.hard : Scalar(0);
  const Scalar soft_violation = scanned.soft > 0 ? scanned.soft : Scalar(0);
  accountMultipliers(qp, kkt);
  kkt.stationarity = stationarityResidual(qp);
  info_.kkt = kkt;
  info_.max_soft_violation = soft_violation > 0 ? soft_violation : Scalar(0);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::accountMultipliers(
    const Qp& qp, KktResiduals<Scalar>& kkt) {
  int saturated = 0, active_u = 0, active_x = 0;
  // Dual feasibility, complementarity and the counts of a row with a multiplier.
  auto account_multiplier = [&](int row, Scalar lam, Scalar above, Scalar below, Scalar w) {
    const RowStatus row_status = status_[row];
    Scalar dual = 0, comp = 0;
    if (isStretched(row_status)) {
      // Stretched: the multiplier must be the penalty's slope w1 + w2 * violation.
      const Scalar past = lam > 0 ? above : below;  // violation on the multiplier's side
      comp = std::abs(std::abs(lam) - w - quadraticWeight(qp, row) * past);
      ++saturated;
    } else {
      // Dual feasibility: lambda > 0 only at the upper side, < 0 at the lower, |lambda| <= w.
      dual = std::abs(lam) > w ? std::abs(lam) - w : Scalar(0);
      // Complementarity: a positive multiplier needs v >= hi (== for non-saturated), etc.
      if (lam > 0) {
        comp = (lam < w) ? std::abs(lam * above) : (above < 0 ? lam * -above : Scalar(0));
      } else {
        comp = (-lam < w) ? std::abs(lam * below) : (below < 0 ? -lam * -below : Scalar(0));
      }
      if (isSaturated(row_status)) ++saturated;
    }
    if (dual > kkt.dual) kkt.dual = dual;
    if (comp > kkt.complementarity) kkt.complementarity = comp;
    if (isInputRow(row)) {
      ++active_u;
    } else {
      ++active_x;
    }
  };
  // Rows are tested a block at a time (one vectorised comparison for the block): nearly all
  // multipliers are zero, and a branch a row was a tenth of the report's time in cruise.
  constexpr int kBlock = 8;
  for (int first = 0; first < kRows; first += kBlock) {
    const int end = first + kBlock < kRows ? first + kBlock : kRows;
    bool any = false;
    for (int row = first; row < end; ++row) any |= lambda_[row] != Scalar(0);
    if (!any) continue;
    for (int row = first; row < end; ++row) {
      const Scalar lam = lambda_[row];
      if (lam == Scalar(0)) continue;
      const Scalar v = value(qp, z_, row);
      account_multiplier(row, lam, v - upper(qp, row), lower(qp, row) - v, softWeight(qp, row));
    }
  }
  info_.saturated_soft = saturated;
  info_.active_input_bounds = active_u;
  info_.active_state_bounds = active_x;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
Scalar DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::stationarityResidual(
    const Qp& qp) const {
  // Stationarity in u with the costates of the dynamics, computed backwards:
  //   pi_N = P x_N + q_N + lam_N,  pi_k = Q x_k + S'u_k + q_k + A'pi_{k+1} + lam_k,
  //   R u_k + S x_k + r_k + B'pi_{k+1} + lam_u,k = 0.
  // The multipliers are added stage by stage where they act (no scratch matrices); S is skipped
  // when it is zero (the usual case), which halves the work.
  using VecX = Eigen::Matrix<Scalar, NX, 1>;
  using VecU = Eigen::Matrix<Scalar, NU, 1>;
  auto add_state_multipliers = [&](int k, VecX& v) {
    const Scalar* lam = lambda_ + kInputRows + (k - 1) * NXB;
    // Most stages have none: skipping them also spares the scattered stores into v.
    bool any = false;
    for (int j = 0; j < NXB; ++j) any |= lam[j] != Scalar(0);
    if (!any) return;
    if (!any_directional_) {
      for (int j = 0; j < NXB; ++j) v(qp.state_bound_index[j]) += lam[j];
      return;
    }
    for (int j = 0; j < NXB; ++j) addStateRowTerm(qp, j, (k - 1) * NXB + j, lam[j], v.col(0));
  };
  Scalar stationarity = 0;
  VecX pi = qp.p_terminal.lazyProduct(z_.x.col(N)) + qp.q_linear.col(N);
  add_state_multipliers(N, pi);
  for (int k = N - 1; k >= 0; --k) {
    VecU res = qp.r_weight.lazyProduct(z_.u.col(k)) + qp.r_linear.col(k) +
               Eigen::Map<const VecU>(lambda_ + k * NU);
    if (has_cross_) res.noalias() += qp.s_cross.lazyProduct(z_.x.col(k));
    factorization_.addBTransposeTimes(pi, res);
    const Scalar m = res.cwiseAbs().maxCoeff();
    if (m > stationarity) stationarity = m;
    if (k > 0) {
      VecX next;
      factorization_.qTimes(z_.x.col(k), next, qp.q_weight);
      next += qp.q_linear.col(k);
      if (has_cross_) next.noalias() += qp.s_cross.transpose().lazyProduct(z_.u.col(k));
      add_state_multipliers(k, next);
      factorization_.addATransposeTimes(pi, next);
      pi = next;
    }
  }
  return stationarity;
}

}  // namespace airtube::solver
