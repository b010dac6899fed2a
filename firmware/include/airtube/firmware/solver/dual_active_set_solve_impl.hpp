#pragma once
/// @file
/// The solve in its named steps (DESIGN.md, "Method"): 1. the start's multipliers and the rows'
/// check, 2. the warm start (dual_active_set_warm_start_impl.hpp), 3. the main loop, which picks
/// the worst violated row and moves its multiplier until the row is on its bound, saturated or
/// stretched. Included through dual_active_set_impl.hpp only.

#include <cmath>
#include <cstdint>

#include "airtube/firmware/solver/dual_active_set_kkt_impl.hpp"

namespace airtube::solver {

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
struct DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::EnteringRow {
  int row = -1;      // p
  Scalar sigma = 0;  // +1 toward the upper bound, -1 toward the lower
  RowStatus start_status = RowStatus::kInactive;
  bool to_upper = false;
  Scalar target = 0;  // the bound it is moved onto
  Scalar weight = 0;  // its L1 weight (+inf if hard)
  bool equality = false;
  Scalar m_pp_bare = 0;         // -value of its own response
  Scalar quadratic_weight = 0;  // its L2 weight
  // With an L2 part p does not saturate at its L1 weight: from there on it is stretched, its
  // target moves by w1 / w2 and its diagonal in M gains 1 / w2 (see workingTarget).
  bool stretched = false;
  // A partial step moves the multipliers only: the next step of p needs p's own value, and that
  // moves at a known rate (takeStep). The iterate follows once p is done, in one pass over the
  // multipliers' changes, instead of a direction pass for every partial step.
  bool z_deferred = false;    // z_ lags the multipliers since a partial step
  Scalar deferred_value = 0;  // then: p's value at the multipliers
  // The rows whose multipliers may move while z_ lags (p and the working set of the first
  // partial step: the set only shrinks until p is done) and their multipliers at z_.
  std::int16_t lag_rows[std::size_t{MaxActive + 1}];
  Scalar lag_lambda[std::size_t{MaxActive + 1}];
  int lag_count = 0;
};

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
struct DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::StepLimit {
  int working_size = 0;       // |W| when the step was computed
  Scalar m_pp = 0;            // p's diagonal of M (with its stretch)
  Scalar schur = 0;           // its Schur complement against the working set
  Scalar value_now = 0;       // p's value before the step
  Scalar t = 0;               // the step's length
  int block = -1;             // the working-set position whose multiplier limits it, if any
  Scalar block_value = 0;     // that multiplier's end of box
  Scalar self_end = 0;        // the end of p's own box
  bool blocked = false;       // a working-set row's multiplier limits it
  bool self_limited = false;  // p's own multiplier does
  bool goes_on = false;       // p is not done after it (blocked, or about to stretch)
};

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::setup(const Qp& qp) {
  factored_ = factorization_.factor(qp);
  has_cross_ = !qp.s_cross.isZero(Scalar(0));
  clearWarmStart();
  return factored_;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
SolveStatus DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::solve(
    const Qp& qp, bool warm, const Settings& settings) {
  info_ = SolveInfo<Scalar>{};
  chol_.clear();
  rememberStartStatuses(warm);
  if (!factored_) return finish(qp, SolveStatus::kNumericalFailure);
  if (!validate(qp)) return finish(qp, SolveStatus::kInvalidProblem);
  // 1. The start's multipliers; the rows' data checked.
  if (!startMultipliers(qp, warm)) return finish(qp, SolveStatus::kInvalidProblem);
  // 2. Warm: factor the previous working set, solve for its multipliers, and drop rows whose
  //    multiplier leaves its box until the start is dual feasible. Cold: z = z(lambda_0).
  if (warm) {
    warmStart(qp, settings);
  } else {
    primalFromMultipliers(qp, z_);
  }
  // 3. The main loop.
  return iterate(qp, settings);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::rememberStartStatuses(bool warm) {
  for (int i = 0; i < kRows; ++i) {
    const auto start = static_cast<std::uint8_t>(warm ? status_[i] : RowStatus::kInactive);
    row_memory_[i] = static_cast<std::uint8_t>((row_memory_[i] & 0x0F) | (start << 4));
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::startMultipliers(const Qp& qp,
                                                                              bool warm) {
  bool rows_valid = true;
  const Scalar inf = Inf::infinity();
  int row = 0;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i, ++row) {
      rows_valid &= startRow(row, qp.u_lower(i, k), qp.u_upper(i, k), inf, Scalar(0), warm);
    }
  }
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < NXB; ++j, ++row) {
      rows_valid &= startRow(row, qp.x_lower(j, k), qp.x_upper(j, k), qp.x_soft_weight(j, k),
                             qp.x_soft_quadratic[j], warm);
    }
  }
  return rows_valid;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::startRow(int row, Scalar lo, Scalar hi,
                                                                      Scalar w, Scalar w2,
                                                                      bool warm) {
  // Saturated soft rows keep their weight, all else starts at zero. A warm status is dropped
  // when its row changed kind (an equality, e.g. a terminal point, became an interval, or back):
  // it was a guess for a different bound. Every comparison is false for NaN, so a NaN bound or
  // weight is rejected with lower > upper, an infinite bound on the wrong side and w <= 0:
  // hi - lo >= 0 is false exactly when lo > hi, either is NaN, lo = +inf or hi = -inf (the
  // differences of equal infinities are NaN), one comparison for the three conditions.
  const bool valid = (hi - lo >= Scalar(0)) & (w > Scalar(0));
  lambda_[row] = Scalar(0);
  const bool equality = lo == hi;
  const bool kind_changed = equality != isEquality(row);
  setEquality(row, equality);
  if (status_[row] == RowStatus::kInactive) return valid;  // nearly every row: nothing to carry
  if (!warm || kind_changed) {
    status_[row] = RowStatus::kInactive;
    return valid;
  }
  // A saturated status needs a pure L1 penalty, a stretched one an L2 part.
  const bool quadratic = std::isfinite(w) && w2 > Scalar(0);
  const RowStatus prior = status_[row];
  if ((isSaturated(prior) && quadratic) || (isStretched(prior) && !quadratic)) {
    status_[row] = RowStatus::kInactive;
  }
  const RowStatus st = status_[row];
  if (isSaturated(st)) {
    const bool upper_side = st == RowStatus::kSaturatedUpper;
    if (std::isfinite(w) && std::isfinite(upper_side ? hi : lo)) {
      lambda_[row] = upper_side ? w : -w;
    } else {
      status_[row] = RowStatus::kInactive;
    }
  }
  return valid;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
SolveStatus DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::iterate(
    const Qp& qp, const Settings& settings) {
  // Pick the worst KKT violation, move its multiplier until the bound holds. `refined`: z and
  // the working-set multipliers were recomputed exactly since the last step (the incremental
  // updates drift, most in float); optimality is only declared then.
  bool refined = false;
  // Partial steps taken without a pass count toward the iteration cap with the passes: every
  // step of the method does.
  int deferred_steps = 0;
  while (true) {
    Scalar sigma = 0;
    BoundViolation violation;
    const int p = mostViolatedRow(qp, settings, sigma, violation);
    if (p < 0) {
      // Nothing moved since z was computed exactly from the multipliers: already refined.
      if (refined || (z_exact_ && chol_.size() == 0)) {
        return finish(qp, SolveStatus::kOptimal, &violation);
      }
      // Unchanged by the refinement (z exact, the working set on its bounds): this scan was
      // of the point it returns, so a second one would find the same.
      if (!refine(qp, settings)) return finish(qp, SolveStatus::kOptimal, &violation);
      refined = true;
      continue;
    }
    refined = false;
    if (info_.iterations >= settings.max_iterations) {
      return finish(qp, SolveStatus::kIterationLimit);
    }
    EnteringRow entering;
    beginEntering(qp, p, sigma, entering);
    SolveStatus ending = SolveStatus::kOptimal;
    if (!enterRow(qp, settings, entering, deferred_steps, ending)) return finish(qp, ending);
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::beginEntering(const Qp& qp, int p,
                                                                           Scalar sigma,
                                                                           EnteringRow& e) {
  // The bound the row is moved onto, and the box its multiplier may move in.
  e.row = p;
  e.sigma = sigma;
  e.start_status = status_[p];
  e.to_upper = (e.start_status == RowStatus::kInactive)
                   ? (sigma > 0)
                   : (e.start_status == RowStatus::kSaturatedUpper);
  e.target = e.to_upper ? upper(qp, p) : lower(qp, p);
  e.weight = softWeight(qp, p);
  e.equality = lower(qp, p) == upper(qp, p);
  directionPass(qp, p, nullptr, false, col_);
  ++info_.iterations;
  ++info_.entering_rows;
  e.m_pp_bare = -value(qp, col_, p);
  e.quadratic_weight = quadraticWeight(qp, p);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::enterRow(const Qp& qp,
                                                                      const Settings& settings,
                                                                      EnteringRow& e,
                                                                      int& deferred_steps,
                                                                      SolveStatus& ending) {
  // Each step is a full step (p joins), a partial step (a working row leaves or changes between
  // held and stretched), or p saturates (pure L1) or becomes stretched (with an L2 part).
  while (true) {
    const StepLimit s = stepLimit(qp, settings, e);
    if (!std::isfinite(s.t)) {
      ending = SolveStatus::kInfeasible;
      return false;
    }
    if (info_.iterations + deferred_steps >= settings.max_iterations) {
      ending = SolveStatus::kIterationLimit;
      return false;
    }
    takeStep(qp, e, s, deferred_steps);
    if (s.blocked) {
      releaseBlockingRow(qp, s);
      continue;  // same p, smaller working set (or a row changed stretch)
    }
    if (s.self_limited) {
      if (settleAtOwnLimit(e, s)) return true;
      continue;
    }
    // Full step: p is on its bound and joins the working set.
    const int nw = s.working_size;
    if (!chol_.append(vec_m_, std::sqrt(s.schur))) {  // |W| = MaxActive already
      ending = SolveStatus::kWorkingSetFull;
      return false;
    }
    working_[nw] = static_cast<std::int16_t>(e.row);
    status_[e.row] = e.stretched
                         ? (e.to_upper ? RowStatus::kStretchedUpper : RowStatus::kStretchedLower)
                         : (e.to_upper ? RowStatus::kUpper : RowStatus::kLower);
    return true;
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
typename DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::StepLimit
DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::stepLimit(const Qp& qp,
                                                                  const Settings& settings,
                                                                  const EnteringRow& e) {
  StepLimit s;
  const int p = e.row;
  const Scalar sigma = e.sigma;
  const int nw = chol_.size();
  s.working_size = nw;
  for (int i = 0; i < nw; ++i) vec_m_[i] = -value(qp, col_, working_[i]);
  chol_.forwardSolve(vec_m_);  // l = L^-1 m
  s.m_pp = e.m_pp_bare + (e.stretched ? Scalar(1) / e.quadratic_weight : Scalar(0));
  Scalar schur = s.m_pp;
  for (int i = 0; i < nw; ++i) schur -= vec_m_[i] * vec_m_[i];
  s.schur = schur;
  for (int i = 0; i < nw; ++i) vec_r_[i] = vec_m_[i];
  chol_.backwardSolve(vec_r_);  // r = M^-1 m
  const bool dependent = !(schur > settings.dependency_tol * s.m_pp);
  s.value_now = e.z_deferred ? e.deferred_value : value(qp, z_, p);
  // Stretched, p is done when its violation equals (|lambda| - w1) / w2; the gap shrinks at rate
  // schur (the value moves at the bare rate, the allowed violation grows at 1 / w2).
  const Scalar viol =
      std::abs(s.value_now - e.target) -
      (e.stretched ? (std::abs(lambda_[p]) - e.weight) / e.quadratic_weight : Scalar(0));
  const Scalar t_full = dependent ? Inf::infinity() : (viol > 0 ? viol : Scalar(0)) / schur;
  // p's own multiplier: from 0 it may grow to the weight (or, for an equality, cross to the
  // other side); from saturation it may shrink to zero (equality: to -weight).
  Scalar t_self = Inf::infinity();
  if (std::isfinite(e.weight) && !e.stretched) {
    const Scalar end = (sigma > 0) ? e.weight : -e.weight;
    const Scalar stop = (e.start_status == RowStatus::kInactive || e.equality) ? end : Scalar(0);
    t_self = (stop - lambda_[p]) / sigma;
    if (t_self < 0) t_self = 0;
  }
  // The working set's multipliers move at -sigma r: the first to reach the end of its box.
  Scalar t_block = Inf::infinity();
  for (int i = 0; i < nw; ++i) {
    const int row = working_[i];
    const Scalar rate = -sigma * vec_r_[i];
    if (rate == Scalar(0)) continue;
    Scalar lo_box, hi_box;
    multiplierBox(qp, row, lo_box, hi_box);
    const Scalar end = rate > 0 ? hi_box : lo_box;
    if (!std::isfinite(end)) continue;
    Scalar t = (end - lambda_[row]) / rate;
    if (t < 0) t = 0;
    if (t < t_block) {
      t_block = t;
      s.block = i;
      s.block_value = end;
    }
  }
  s.t = t_full < t_self ? (t_full < t_block ? t_full : t_block)
                        : (t_self < t_block ? t_self : t_block);
  if (!std::isfinite(s.t)) return s;
  // What limits the step decides whether p goes on (a blocking row, or p becoming stretched) or
  // is done.
  s.blocked = s.t == t_block && s.block >= 0 && t_block <= t_full && t_block <= t_self;
  s.self_limited = !s.blocked && s.t == t_self && t_self <= t_full;
  s.self_end = (e.start_status == RowStatus::kInactive || e.equality)
                   ? ((sigma > 0) ? e.weight : -e.weight)
                   : Scalar(0);
  s.goes_on =
      s.blocked || (s.self_limited && e.quadratic_weight > Scalar(0) && s.self_end != Scalar(0));
  return s;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::takeStep(const Qp& qp, EnteringRow& e,
                                                                      const StepLimit& s,
                                                                      int& deferred_steps) {
  const int p = e.row;
  const int nw = s.working_size;
  const Scalar step = e.sigma * s.t;
  if (s.t == Scalar(0)) ++info_.zero_steps;
  const bool defer = s.goes_on && (nw > 0 || e.z_deferred);
  if (defer && !e.z_deferred) {
    e.lag_rows[0] = static_cast<std::int16_t>(p);
    e.lag_lambda[0] = lambda_[p];
    for (int i = 0; i < nw; ++i) {
      e.lag_rows[i + 1] = working_[i];
      e.lag_lambda[i + 1] = lambda_[working_[i]];
    }
    e.lag_count = nw + 1;
  }
  lambda_[p] += step;
  for (int i = 0; i < nw; ++i) lambda_[working_[i]] -= step * vec_r_[i];
  if (nw == 0 && !e.z_deferred) {
    // No working set: the direction is the response itself (no pass).
    z_.x += step * col_.x;
    z_.u += step * col_.u;
    z_exact_ = false;
  } else if (defer) {
    // Along the direction col_ - sum_i r_i col_(w_i), p's value moves at
    // value(col_, p) - sum_i r_i value(col_(w_i), p) = -m_pp_bare + r'm: the responses are
    // symmetric, value(col_(w_i), p) = value(col_, w_i) = -m_i. That is -(schur - p's stretch
    // diagonal).
    const Scalar rate = -(s.schur - (s.m_pp - e.m_pp_bare));
    e.deferred_value = s.value_now + step * rate;
    e.z_deferred = true;
    z_exact_ = false;
    ++deferred_steps;
  } else if (e.z_deferred) {
    // p is done: the iterate follows every multiplier change since it lagged, in one pass (z is
    // linear in the multipliers).
    for (int i = 0; i < e.lag_count; ++i) {
      e.lag_lambda[i] = lambda_[e.lag_rows[i]] - e.lag_lambda[i];
    }
    multiplierChangePass(qp, e.lag_rows, e.lag_lambda, e.lag_count, dir_);
    ++info_.iterations;
    z_.x += dir_.x;
    z_.u += dir_.u;
    z_exact_ = false;
  } else {
    directionPass(qp, p, vec_r_, true, dir_);
    ++info_.iterations;
    z_.x += step * dir_.x;
    z_.u += step * dir_.u;
    z_exact_ = false;
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::releaseBlockingRow(
    const Qp& qp, const StepLimit& s) {
  const int row = working_[s.block];
  const RowStatus st = status_[row];
  lambda_[row] = s.block_value;
  ++info_.drops;
  if (isStretched(st)) {
    // Back to its L1 weight: held at the bound again.
    changeStretch(qp, s.block,
                  st == RowStatus::kStretchedUpper ? RowStatus::kUpper : RowStatus::kLower);
    return;
  }
  if (s.block_value != Scalar(0) && quadraticWeight(qp, row) > Scalar(0)) {
    changeStretch(qp, s.block,
                  s.block_value > 0 ? RowStatus::kStretchedUpper : RowStatus::kStretchedLower);
    return;
  }
  RowStatus next = RowStatus::kInactive;
  if (s.block_value != Scalar(0)) {
    next = s.block_value > 0 ? RowStatus::kSaturatedUpper : RowStatus::kSaturatedLower;
  }
  removeFromWorkingSet(s.block, next, s.block_value);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::settleAtOwnLimit(EnteringRow& e,
                                                                              const StepLimit& s) {
  // p's multiplier reached the end of its box without the bound being met.
  const Scalar end = s.self_end;
  lambda_[e.row] = end;
  if (e.quadratic_weight > Scalar(0) && end != Scalar(0)) {
    e.stretched = true;  // keeps moving, now past its bound
    return false;
  }
  status_[e.row] = end == Scalar(0) ? RowStatus::kInactive
                   : end > 0        ? RowStatus::kSaturatedUpper
                                    : RowStatus::kSaturatedLower;
  return true;
}

}  // namespace airtube::solver
