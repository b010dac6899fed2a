#pragma once
/// @file
/// The solver's warm start: the last solve's working set re-factored for the next problem
/// (step 2 of solve), the dual-feasibility repair of its multipliers, and the shift of the row
/// statuses from one MPC period to the next with what it learns (DESIGN.md, "Warm start").
/// Included through dual_active_set_impl.hpp only.

#include <cmath>
#include <cstdint>

#include "airtube/firmware/solver/dual_active_set_working_set_impl.hpp"

namespace airtube::solver {

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
struct DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::WarmCandidates {
  std::int16_t row[std::size_t{MaxActive}];  // candidates in row order: inputs, then states
  RowStatus status[std::size_t{MaxActive}];  // the status each had
  Scalar value[std::size_t{MaxActive}];      // candidate c's value at z(lambda_0)
  std::int16_t
      working_candidate[std::size_t{MaxActive}];  // candidate index of each working-set entry
  int count = 0;
  int input_count = 0;
  // Every candidate fits one sweep: their values at z(lambda_0) are read off the sweep (one dot
  // product a stage and row) instead of a pass for z(lambda_0). With more sweeps the dot
  // products would cost more than the pass they save.
  bool adjoint = false;
};

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::warmStart(const Qp& qp,
                                                                       const Settings& settings) {
  Scalar start_value[std::size_t{MaxActive}];  // working-set row i's value at z(lambda_0)
  factorWarmStart(qp, settings, start_value);
  for (int guard = 0; guard <= MaxActive && chol_.size() > 0; ++guard) {
    const int worst = worstStartMultiplier(qp, start_value);
    if (worst < 0) break;
    dropFromWarmStart(qp, worst, start_value);
  }
  for (int i = 0; i < chol_.size(); ++i) lambda_[working_[i]] = vec_r_[i];
  // z(lambda): unless nothing was kept and z_ already is z(lambda_0).
  if (chol_.size() > 0 || !z_exact_) primalFromMultipliers(qp, z_);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
int DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::worstStartMultiplier(
    const Qp& qp, const Scalar* start_value) {
  for (int i = 0; i < chol_.size(); ++i) {
    const int row = working_[i];
    const Scalar bound = workingTarget(qp, row);
    vec_r_[i] = start_value[i] - bound;
  }
  chol_.forwardSolve(vec_r_);
  chol_.backwardSolve(vec_r_);
  int worst = -1;
  Scalar worst_excess = 0;
  for (int i = 0; i < chol_.size(); ++i) {
    const int row = working_[i];
    Scalar lo_box, hi_box;
    multiplierBox(qp, row, lo_box, hi_box);
    Scalar excess = 0;  // how far the multiplier is outside its box
    if (vec_r_[i] < lo_box) {
      excess = lo_box - vec_r_[i];
    } else if (vec_r_[i] > hi_box) {
      excess = vec_r_[i] - hi_box;
    }
    if (excess > worst_excess) {
      worst_excess = excess;
      worst = i;
    }
  }
  return worst;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::dropFromWarmStart(
    const Qp& qp, int worst, Scalar* start_value) {
  // A soft row whose multiplier runs past its L1 weight on its own side is more likely
  // violated at the answer than inactive: it saturates (multiplier +-weight, out of the
  // working set) rather than leaving with 0, and the others' values take its multiplier
  // (value_i += lambda_s Y_s[i] = -lambda_s M_is, M's column from the factor).
  const int worst_row = working_[worst];
  Scalar lo_box, hi_box;
  multiplierBox(qp, worst_row, lo_box, hi_box);
  const Scalar weight = softWeight(qp, worst_row);
  const bool pure_l1 = std::isfinite(weight) && !(quadraticWeight(qp, worst_row) > Scalar(0));
  // (Only just past: a multiplier beyond twice the weight says the guess is wrong there, and
  // saturating at a large weight would start the iterate far from the answer.)
  const bool past_low = vec_r_[worst] < lo_box && lo_box == -weight && vec_r_[worst] > -2 * weight;
  const bool past_high = vec_r_[worst] > hi_box && hi_box == weight && vec_r_[worst] < 2 * weight;
  if (pure_l1 && (past_low || past_high)) {
    const Scalar lambda_s = past_high ? weight : -weight;
    Scalar column[std::size_t{MaxActive}];
    chol_.productColumn(worst, column);
    for (int i = 0; i < chol_.size(); ++i) start_value[i] -= lambda_s * column[i];
    removeFromWorkingSet(worst, past_high ? RowStatus::kSaturatedUpper : RowStatus::kSaturatedLower,
                         lambda_s);
    z_exact_ = false;  // z_ (if a pass made it) is z(lambda_0) without this multiplier
  } else {
    removeFromWorkingSet(worst, RowStatus::kInactive, Scalar(0));
  }
  for (int i = worst; i < chol_.size(); ++i) start_value[i] = start_value[i + 1];
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::factorWarmStart(
    const Qp& qp, const Settings& settings, Scalar* start_value) {
  constexpr int kBatch = RiccatiFactorization<Scalar, NX, NU, N>::kBatch;
  constexpr int kRoom = NX * (N + 1);  // values of the responses at the candidates: dir_.x
  if (allInactive()) {                 // nothing held at the end of the last solve
    primalFromMultipliers(qp, z_);
    return;
  }
  WarmCandidates w;
  collectWarmCandidates(qp, w);
  w.adjoint = w.count > 0 && w.count <= kBatch;
  if (w.adjoint) {
    adjointStartTerms(qp, w.row, w.count, w.input_count, w.value);
    z_exact_ = false;  // z_ is still the last solve's
  } else {
    primalFromMultipliers(qp, z_);
    for (int c = 0; c < w.count; ++c) w.value[c] = value(qp, z_, w.row[c]);
  }
  if (w.count == 0) return;
  // As many responses a sweep as kBatch and the room for their values in dir_.x allow.
  const int room_per_row = kRoom / w.count;
  const int per_sweep = room_per_row < kBatch ? (room_per_row < 1 ? 1 : room_per_row) : kBatch;
  const Scalar* values = dir_.x.data();
  for (int first = 0; first < w.count; first += per_sweep) {
    const int batch = w.count - first < per_sweep ? w.count - first : per_sweep;
    sweepWarmCandidates(qp, w, first, batch);
    info_.iterations += batch;
    info_.warm_start_rows += batch;
    ++info_.warm_start_passes;
    // Append the batch's rows one by one, as single passes would have.
    for (int b = 0; b < batch; ++b) {
      appendWarmCandidate(qp, settings, w, first + b, values + b * w.count);
    }
  }
  for (int i = 0; i < chol_.size(); ++i) start_value[i] = w.value[w.working_candidate[i]];
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::collectWarmCandidates(
    const Qp& qp, WarmCandidates& w) {
  constexpr int kRoom = NX * (N + 1);
  constexpr int kMaxCandidates = MaxActive < kRoom ? MaxActive : kRoom;
  for (int row = 0; row < kRows; ++row) {
    const RowStatus st = status_[row];
    if (!inWorkingSet(st)) continue;
    const Scalar bound = workingTarget(qp, row);
    status_[row] = RowStatus::kInactive;
    if (!std::isfinite(bound) || w.count >= kMaxCandidates) continue;  // left out: only a guess
    w.row[w.count] = static_cast<std::int16_t>(row);
    w.status[w.count] = st;
    w.input_count += isInputRow(row) ? 1 : 0;
    ++w.count;
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::sweepWarmCandidates(const Qp& qp,
                                                                                 WarmCandidates& w,
                                                                                 int first,
                                                                                 int batch) {
  using Factorization = RiccatiFactorization<Scalar, NX, NU, N>;
  constexpr int kBatch = Factorization::kBatch;
  // Scratch while the working set is re-factored: the responses' feedforward terms live in
  // col_.x, their values at the candidate rows in dir_.x (neither is in use here; qx_ and ru_
  // hold the linear terms of the start).
  // kBatch * NU <= NX, or kBatch = 1 when NU > NX: then the response's u block (NU x N) holds
  // the terms.
  static_assert(kBatch * NU <= NX || kBatch == 1, "the feedforward terms must fit col_");
  Scalar* const d_store = kBatch * NU <= NX ? col_.x.data() : col_.u.data();
  Scalar* values = dir_.x.data();  // values[b * count + i]: response b at candidate i
  const int count = w.count;
  const std::int16_t* candidate = w.row;
  typename Factorization::UnitRow unit[std::size_t{kBatch}];
  for (int b = 0; b < batch; ++b) {
    const int row = candidate[first + b];
    unit[b].stage = rowStage(row);
    unit[b].input = isInputRow(row);
    if (unit[b].input) {
      unit[b].terms = 1;
      unit[b].comps[0] = row % NU;
      unit[b].coeff[0] = Scalar(1);
      continue;
    }
    const int s = row - kInputRows;
    unit[b].terms = 0;
    forEachRowTerm(qp, s % NXB, s, [&](int i, Scalar g) {
      unit[b].comps[unit[b].terms] = i;
      unit[b].coeff[unit[b].terms++] = g;
    });
  }
  // Walk the candidates with the stages: inputs of stage k and states of stage k + 1.
  int next_input = 0, next_state = w.input_count;
  // Y_b' (qx_, ru_) over the stages so far, summed stage by stage with the rounding error of
  // each addition carried (Neumaier): the stages' terms are large and of both signs (the pull
  // toward the reference against the free trajectory's cost), their sum a row's offset.
  Scalar adjoint_sum[std::size_t{kBatch}] = {};
  Scalar adjoint_carry[std::size_t{kBatch}] = {};
  const bool adjoint = w.adjoint;
  const int input_count = w.input_count;
  factorization_.solveUnitBatch(unit, batch, d_store, [&](int k, const auto& u, const auto& x) {
    if (adjoint) {  // plain loops: the same order of every sum on every target
      for (int b = 0; b < batch; ++b) {
        // Four partial sums, combined pairwise: a chain of NU + NX dependent additions a
        // stage and row was the sweep's critical path (the order is still fixed).
        Scalar part[4] = {};
        for (int i = 0; i < NU; ++i) part[i % 4] += u(i, b) * ru_(i, k);
        for (int i = 0; i < NX; ++i) part[(NU + i) % 4] += x(i, b) * qx_(i, k + 1);
        const Scalar stage_sum = (part[0] + part[1]) + (part[2] + part[3]);
        const Scalar total = adjoint_sum[b] + stage_sum;
        adjoint_carry[b] += std::abs(adjoint_sum[b]) >= std::abs(stage_sum)
                                ? (adjoint_sum[b] - total) + stage_sum
                                : (stage_sum - total) + adjoint_sum[b];
        adjoint_sum[b] = total;
      }
    }
    for (; next_input < input_count && rowStage(candidate[next_input]) == k; ++next_input) {
      const int i = candidate[next_input] % NU;
      for (int b = 0; b < batch; ++b) values[b * count + next_input] = u(i, b);
    }
    for (; next_state < count && rowStage(candidate[next_state]) == k + 1; ++next_state) {
      const int s = candidate[next_state] - kInputRows;
      for (int b = 0; b < batch; ++b) {
        values[b * count + next_state] = stateRowValue(qp, s % NXB, s, x.col(b));
      }
    }
  });
  if (adjoint) {
    for (int b = 0; b < batch; ++b) w.value[first + b] += adjoint_sum[b] + adjoint_carry[b];
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::appendWarmCandidate(
    const Qp& qp, const Settings& settings, WarmCandidates& w, int c, const Scalar* response) {
  const int nw = chol_.size();
  const Scalar m_pp =
      -response[c] +
      (isStretched(w.status[c]) ? Scalar(1) / quadraticWeight(qp, w.row[c]) : Scalar(0));
  for (int i = 0; i < nw; ++i) vec_m_[i] = -response[w.working_candidate[i]];
  chol_.forwardSolve(vec_m_);
  Scalar schur = m_pp;
  for (int i = 0; i < nw; ++i) schur -= vec_m_[i] * vec_m_[i];
  if (!(schur > settings.dependency_tol * m_pp)) return;  // dependent: leave it out
  // The candidates are at most MaxActive (collectWarmCandidates): a full factor leaves it out.
  if (!chol_.append(vec_m_, std::sqrt(schur))) return;
  working_[nw] = w.row[c];
  w.working_candidate[nw] = static_cast<std::int16_t>(c);
  status_[w.row[c]] = w.status[c];
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::adjointStartTerms(
    const Qp& qp, const std::int16_t* candidate, int count, int input_count, Scalar* value) {
  using VecX = Eigen::Matrix<Scalar, NX, 1>;
  qx_ = qp.q_linear;
  ru_ = qp.r_linear;
  addMultipliersToLinearTerms(qp);
  for (int c = 0; c < input_count; ++c) value[c] = Scalar(0);  // t0 has u = 0
  // t0 stage by stage: x_{k+1} = A x_k + c_k. Its cost gradient W t0 is Q x_k on the states
  // (P at the end), S x_k on the inputs (u = 0 leaves no S'u); plain loops where the order of
  // a sum matters.
  VecX x = qp.x0;
  int next_state = input_count;
  for (int k = 0; k < N; ++k) {
    if (has_cross_) {
      for (int i = 0; i < NU; ++i) {
        Scalar sum = ru_(i, k);
        for (int j = 0; j < NX; ++j) sum += qp.s_cross(i, j) * x(j);
        ru_(i, k) = sum;
      }
    }
    VecX next;
    factorization_.productA(x, next);
    next += qp.c.col(k);
    for (; next_state < count && rowStage(candidate[next_state]) == k + 1; ++next_state) {
      const int s = candidate[next_state] - kInputRows;
      value[next_state] = stateRowValue(qp, s % NXB, s, next);
    }
    if (k + 1 < N) {
      VecX q_next;
      factorization_.qTimes(next, q_next, qp.q_weight);
      qx_.col(k + 1) += q_next;
    } else {
      for (int i = 0; i < NX; ++i) {
        Scalar sum = qx_(i, N);
        for (int j = 0; j < NX; ++j) sum += qp.p_terminal(i, j) * next(j);
        qx_(i, N) = sum;
      }
    }
    x = next;
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::restoreWarmStart() {
  for (int i = 0; i < kRows; ++i) status_[i] = static_cast<RowStatus>((row_memory_[i] >> 4) & 7);
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::clearWarmStart() {
  for (int i = 0; i < kRows; ++i) status_[i] = RowStatus::kInactive;
  for (int j = 0; j < NXB; ++j) front_lead_[j] = 0;
  have_previous_ = false;
  prefer_unshifted_ = false;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::setEquality(int row,
                                                                                bool equality) {
  row_memory_[row] = static_cast<std::uint8_t>(equality ? (row_memory_[row] | kEqualityBit)
                                                        : (row_memory_[row] & ~kEqualityBit));
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
inline int DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::firstHeldStage(int j) const {
  for (int k = 1; k <= N; ++k) {
    if (isHeld(status_[stateRow(k, j)])) return k;
  }
  return 0;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::shiftRowBlock(int first, int count,
                                                                           int stride, bool shift) {
  // Stage k takes stage k+1's row; the last stage keeps its own: the stage appended at the end
  // of the horizon is guessed to be like the one before it. Each row's memory keeps its own
  // status (learnShiftPreference compares both guesses) and the equality bit of the row its
  // status comes from. Straight byte loops in increasing order (vectorised where the target
  // has SIMD): a row's source lies ahead of it, so it is read before it is overwritten.
  const int shifted_end = first + count - stride;
  int row = first;
  if (shift) {
    for (; row < shifted_end; ++row) {
      row_memory_[row] = static_cast<std::uint8_t>(static_cast<std::uint8_t>(status_[row]) |
                                                   (row_memory_[row + stride] & kEqualityBit));
      status_[row] = status_[row + stride];
    }
  }
  for (; row < first + count; ++row) {
    row_memory_[row] = static_cast<std::uint8_t>(static_cast<std::uint8_t>(status_[row]) |
                                                 (row_memory_[row] & kEqualityBit));
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::shiftWarmStart() {
  have_previous_ = true;
  const bool shift = !prefer_unshifted_;  // see DESIGN.md, "Warm start"
  shiftRowBlock(0, kInputRows, NU, shift);
  shiftRowBlock(kInputRows, kRows - kInputRows, NXB, shift);
  if (shift) extendHeldFronts();
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::extendHeldFronts() {
  for (int j = 0; j < NXB; ++j) {
    const int lead = front_lead_[j];
    const int k = lead > 0 ? firstHeldStage(j) : 0;
    if (k == 0) continue;
    // The first held block of the component: held on `lead` stages before its front too, at the
    // same bound (and with the equality bit of the row whose status they take).
    const int row = stateRow(k, j);
    for (int e = k - 1; e >= 1 && e >= k - lead; --e) {
      const int ext = stateRow(e, j);
      if (status_[ext] != RowStatus::kInactive) break;
      status_[ext] = status_[row];
      row_memory_[ext] = static_cast<std::uint8_t>((row_memory_[ext] & ~kEqualityBit) |
                                                   (row_memory_[row] & kEqualityBit));
    }
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::learnFrontLeads() {
  // Where the shifted guess put the front of each component's first held block (stage k took
  // stage k + 1's status) and where the answer has it. A block that grows toward the present
  // (a bank that must start earlier with every step of a turn, a wall reached sooner) runs
  // ahead of the shift by about the same lead the next period.
  for (int j = 0; j < NXB; ++j) front_lead_[j] = 0;
  if (prefer_unshifted_) return;  // the next guess is not shifted: nothing to extend
  for (int j = 0; j < NXB; ++j) {
    int guessed = 0;
    for (int k = 1; k < N && guessed == 0; ++k) {
      if (isHeld(previousStatus(stateRow(k + 1, j)))) guessed = k;
    }
    const int now = firstHeldStage(j);
    if (guessed == 0 || now == 0 || now >= guessed) continue;
    // Only a block grown in one piece, at the guessed front's bound.
    const RowStatus side = previousStatus(stateRow(guessed + 1, j));
    bool whole = true;
    for (int k = now; k <= guessed && whole; ++k) whole = status_[stateRow(k, j)] == side;
    if (!whole) continue;
    const int lead = guessed - now;
    front_lead_[j] = static_cast<std::int8_t>(lead < kMaxFrontLead ? lead : kMaxFrontLead);
  }
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::allInactive() const {
  // kInactive is 0: one OR over the status bytes (vectorised) instead of a branch a row.
  static_assert(static_cast<int>(RowStatus::kInactive) == 0, "the OR test needs kInactive = 0");
  std::uint8_t any = 0;
  for (int row = 0; row < kRows; ++row) any |= static_cast<std::uint8_t>(status_[row]);
  return any == 0;
}

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::learnShiftPreference() {
  if (!have_previous_) return;
  have_previous_ = false;
  // The usual cruise step: nothing held before, in the guess or now. Both guesses were then
  // right everywhere (the shift is kept) and no block has a front to extrapolate: the counts
  // below would find exactly that. One OR over the bytes instead.
  std::uint8_t any = 0;
  for (int row = 0; row < kRows; ++row) {
    any |= static_cast<std::uint8_t>(row_memory_[row] & 0x77) |
           static_cast<std::uint8_t>(status_[row]);
  }
  if (any == 0) {
    prefer_unshifted_ = false;
    for (int j = 0; j < NXB; ++j) front_lead_[j] = 0;
    return;
  }
  // How many rows each guess got wrong (flat loops: the shifted guess of a row is the previous
  // status NU or NXB rows on, except on the last stage, which kept its own).
  // The last stage's rows are the same in both guesses, so only the others are compared.
  int wrong_shifted = 0, wrong_unshifted = 0;
  // When the guess was the shifted one (prefer_unshifted_ is still the choice that made it), it
  // is what the solve started from: the extended fronts count with it.
  auto count = [&](int row, int next_row) {
    wrong_unshifted += previousStatus(row) != status_[row] ? 1 : 0;
    const RowStatus shifted = prefer_unshifted_ ? previousStatus(next_row) : startStatus(row);
    wrong_shifted += shifted != status_[row] ? 1 : 0;
  };
  constexpr int kLastInputStage = kInputRows - NU, kLastStateStage = kRows - NXB;
  for (int row = 0; row < kLastInputStage; ++row) count(row, row + NU);
  for (int row = kInputRows; row < kLastStateStage; ++row) count(row, row + NXB);
  prefer_unshifted_ = wrong_unshifted < wrong_shifted;
  learnFrontLeads();
}

}  // namespace airtube::solver
