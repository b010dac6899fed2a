#pragma once
/// @file
/// Dual active-set solver for OcpQp with a fixed Riccati factorisation and a Schur complement on
/// the active bounds. See DESIGN.md beside this file for the method and its cost.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>

#include "airtube/firmware/solver/ocp_qp.hpp"
#include "airtube/firmware/solver/packed_cholesky.hpp"
#include "airtube/firmware/solver/riccati.hpp"
#include "airtube/firmware/solver/solver_status.hpp"

namespace airtube::solver {

/// Where a bound row stands. Rows are numbered inputs first (k * NU + i, k = 0..N-1), then
/// state bounds (N NU + (k - 1) NXB + j, k = 1..N).
enum class RowStatus : std::uint8_t {
  kInactive = 0,        ///< multiplier zero
  kUpper = 1,           ///< in the working set, held at its upper bound
  kLower = 2,           ///< in the working set, held at its lower bound
  kSaturatedUpper = 3,  ///< soft, violated above: multiplier = +weight
  kSaturatedLower = 4,  ///< soft, violated below: multiplier = -weight
  /// Soft with an L2 part, violated above: in the working set with multiplier
  /// w1 + w2 (x - upper), i.e. held at upper + (lambda - w1) / w2.
  kStretchedUpper = 5,
  kStretchedLower = 6,  ///< the same below: multiplier -w1 - w2 (lower - x)
};

/// Statuses of rows in the working set (held with equality, at a bound or stretched past it).
inline bool inWorkingSet(RowStatus st) {
  return st == RowStatus::kUpper || st == RowStatus::kLower || st == RowStatus::kStretchedUpper ||
         st == RowStatus::kStretchedLower;
}

template <typename Scalar>
struct SolverSettings {
  int max_iterations = 400;  ///< cap on direction passes (adds + drops)
  /// A bound counts as violated beyond tol * (1 + |bound|).
  Scalar feasibility_tol = std::is_same<Scalar, float>::value ? Scalar(2e-5) : Scalar(1e-9);
  /// A new bound whose Schur complement is below this share of its diagonal is dependent.
  Scalar dependency_tol = std::is_same<Scalar, float>::value ? Scalar(1e-6) : Scalar(1e-12);
};

/// The solver. All memory is inside the object (no heap); construct it once, statically.
/// MaxActive is the capacity of the working set (bounds held with equality at once).
template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive = 64>
class DualActiveSetSolver {
 public:
  using Qp = OcpQp<Scalar, NX, NU, N, NXB>;
  using Traj = Trajectory<Scalar, NX, NU, N>;
  static constexpr int kInputRows = N * NU;
  static constexpr int kRows = N * NU + N * NXB;

  /// Factors A, B, Q, R, S, P. Call again whenever they change; q, r, c, x0 and bounds may change
  /// freely between solves. Returns false on a non-positive-definite R + B'PB.
  /// (Defined out of the class so that an explicit instantiation declaration covers it: the
  /// factorization it calls is the heaviest template code to compile.)
  bool setup(const Qp& qp);

  /// Solves qp (whose matrices must be those given to setup). With `warm`, starts from the row
  /// statuses left by the last solve (or by shiftWarmStart); otherwise from no active bound.
  SolveStatus solve(const Qp& qp, bool warm, const SolverSettings<Scalar>& settings = {});

  /// Prepares the warm start of the next MPC problem (which starts one period later): every row
  /// status moves one stage earlier (the last stage keeps its own), unless the last solve's
  /// active set stayed where it was in the horizon rather than moving with time (a terminal
  /// point, the tube's floor near the horizon's end); then the statuses stay as they are. The
  /// solver learns which of the two guesses was right from each solve (DESIGN.md, "Warm start").
  void shiftWarmStart();
  /// After a solve that did not end optimal: the row statuses it started from come back, so
  /// the next warm start is the last good guess (shifted on) rather than the failed iterate.
  void restoreWarmStart() {
    for (int i = 0; i < kRows; ++i) status_[i] = static_cast<RowStatus>((row_memory_[i] >> 4) & 7);
  }
  void clearWarmStart() {
    for (int i = 0; i < kRows; ++i) status_[i] = RowStatus::kInactive;
    for (int j = 0; j < NXB; ++j) front_lead_[j] = 0;
    have_previous_ = false;
    prefer_unshifted_ = false;
  }

  const Traj& solution() const { return z_; }
  const SolveInfo<Scalar>& info() const { return info_; }
  /// Multiplier of a row: > 0 pushes down from the upper bound, < 0 up from the lower.
  Scalar multiplier(int row) const { return lambda_[row]; }
  RowStatus rowStatus(int row) const { return status_[row]; }
  const RiccatiFactorization<Scalar, NX, NU, N>& factorization() const { return factorization_; }

  /// Stage and component of a row.
  static int rowStage(int row) {
    return row < kInputRows ? row / NU : 1 + (row - kInputRows) / NXB;
  }

 private:
  using Inf = std::numeric_limits<Scalar>;

  // --- data access by row ---------------------------------------------------------------------
  static bool isInputRow(int row) { return row < kInputRows; }
  Scalar lower(const Qp& qp, int row) const {
    return isInputRow(row) ? qp.u_lower(row % NU, row / NU)
                           : qp.x_lower((row - kInputRows) % NXB, (row - kInputRows) / NXB);
  }
  Scalar upper(const Qp& qp, int row) const {
    return isInputRow(row) ? qp.u_upper(row % NU, row / NU)
                           : qp.x_upper((row - kInputRows) % NXB, (row - kInputRows) / NXB);
  }
  Scalar softWeight(const Qp& qp, int row) const {
    return isInputRow(row) ? Inf::infinity()
                           : qp.x_soft_weight((row - kInputRows) % NXB, (row - kInputRows) / NXB);
  }
  static Scalar value(const Qp& qp, const Traj& t, int row) {
    if (isInputRow(row)) return t.u(row % NU, row / NU);
    const int s = row - kInputRows;
    return stateRowValue(qp, s % NXB, s, t.x.col(1 + s / NXB));
  }
  void addLinear(const Qp& qp, int row, Scalar coeff) {
    if (isInputRow(row)) {
      ru_(row % NU, row / NU) += coeff;
    } else {
      const int s = row - kInputRows;
      addStateRowTerm(qp, s % NXB, s, coeff, qx_.col(1 + s / NXB));
    }
  }
  /// Calls visit(component, coefficient) for each term of state row j at the stage whose
  /// column of x_row_coeff is `col` = (k - 1) NXB + j: one term with coefficient 1 for a plain
  /// row, up to kMaxRowTerms for a directional one.
  template <typename Visit>
  static void forEachRowTerm(const Qp& qp, int j, int col, Visit visit) {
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
  /// State row j's value at one stage's state x (a column view).
  template <typename Col>
  static Scalar stateRowValue(const Qp& qp, int j, int col, const Col& x) {
    if (!qp.isDirectionalRow(j)) return x(qp.state_bound_index[j]);
    Scalar v = 0;
    forEachRowTerm(qp, j, col, [&](int i, Scalar g) { v += g * x(i); });
    return v;
  }
  /// x += coeff g_jk: the row's gradient, scaled (a multiplier acting as a linear cost). `x` is a
  /// column view of a linear-term matrix.
  template <typename Col>
  static void addStateRowTerm(const Qp& qp, int j, int col, Scalar coeff, Col x) {
    if (!qp.isDirectionalRow(j)) {
      x(qp.state_bound_index[j]) += coeff;
      return;
    }
    forEachRowTerm(qp, j, col, [&](int i, Scalar g) { x(i) += coeff * g; });
  }

  /// L2 weight of a row's violation (0 for input rows, hard rows and rows without one).
  Scalar quadraticWeight(const Qp& qp, int row) const {
    if (isInputRow(row) || !std::isfinite(softWeight(qp, row))) return Scalar(0);
    return qp.x_soft_quadratic[(row - kInputRows) % NXB];
  }
  /// The value a working-set row is held at: its bound, or for a stretched row its bound moved
  /// by w1 / w2 (so that value - bound = (|lambda| - w1) / w2 with the 1 / w2 on M's diagonal).
  Scalar workingTarget(const Qp& qp, int row) const {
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
  /// What a working-set row adds to the diagonal of M: 1 / w2 when stretched, else 0.
  Scalar workingDiagonal(const Qp& qp, int row) const {
    const RowStatus st = status_[row];
    const bool stretched = st == RowStatus::kStretchedUpper || st == RowStatus::kStretchedLower;
    return stretched ? Scalar(1) / quadraticWeight(qp, row) : Scalar(0);
  }

  /// The interval a working-set row's multiplier may take: [0, w] held at its upper bound,
  /// [-w, 0] at its lower, [-w, w] for an equality (w = soft weight, +inf if hard); stretched:
  /// [w, inf) above, (-inf, -w] below.
  void multiplierBox(const Qp& qp, int row, Scalar& lo_box, Scalar& hi_box) const {
    const Scalar w = softWeight(qp, row);
    const RowStatus st = status_[row];
    if (st == RowStatus::kStretchedUpper || st == RowStatus::kStretchedLower) {
      lo_box = st == RowStatus::kStretchedUpper ? w : -Inf::infinity();
      hi_box = st == RowStatus::kStretchedUpper ? Inf::infinity() : -w;
      return;
    }
    const bool equality = lower(qp, row) == upper(qp, row);
    lo_box = (st == RowStatus::kUpper && !equality) ? Scalar(0) : -w;
    hi_box = (st == RowStatus::kLower && !equality) ? Scalar(0) : w;
  }
  /// A working-set row that changes between held at its bound and stretched past it (its
  /// multiplier reached the L1 weight): its column of M is rebuilt from the factor (M = L L'),
  /// the row removed and appended again with the new diagonal. O(|W|^2), no pass.
  void changeStretch(const Qp& qp, int position, RowStatus new_status);
  bool validate(const Qp& qp);
  /// Every number of m is finite. x * 0 is 0 for every finite x and NaN for NaN and +-inf: one
  /// sum checks a whole matrix (two operations a number, vectorised; allFinite() takes twice
  /// that).
  template <typename Derived>
  static bool allFiniteQuick(const Eigen::MatrixBase<Derived>& m) {
    return (m.array() * Scalar(0)).sum() == Scalar(0);
  }
  /// shiftWarmStart on the rows first .. first + count - 1, stages of `stride` rows (inputs or
  /// bounded states): each row's stage takes the next stage's status when `shift`, the last
  /// stage keeps its own.
  void shiftRowBlock(int first, int count, int stride, bool shift);
  /// No row has a status other than inactive (the usual cruise step): nothing to carry.
  bool allInactive() const;
  /// After an optimal solve that followed shiftWarmStart: which guess predicted it better.
  void learnShiftPreference();
  void learnFrontLeads();
  void extendHeldFronts();
  static bool isHeld(RowStatus st) { return st == RowStatus::kUpper || st == RowStatus::kLower; }
  /// The first stage (1..N) at which component j's row is held, 0 if none.
  int firstHeldStage(int j) const {
    for (int k = 1; k <= N; ++k) {
      if (isHeld(status_[stateRow(k, j)])) return k;
    }
    return 0;
  }
  static int stateRow(int stage, int component) {
    return kInputRows + (stage - 1) * NXB + component;
  }
  bool isEquality(int row) const { return (row_memory_[row] & kEqualityBit) != 0; }
  void setEquality(int row, bool equality) {
    row_memory_[row] = static_cast<std::uint8_t>(equality ? (row_memory_[row] | kEqualityBit)
                                                          : (row_memory_[row] & ~kEqualityBit));
  }
  RowStatus previousStatus(int row) const { return static_cast<RowStatus>(row_memory_[row] & 7); }
  RowStatus startStatus(int row) const {
    return static_cast<RowStatus>((row_memory_[row] >> 4) & 7);
  }
  /// qx_ += lambda on state rows, ru_ += lambda on input rows (stage by stage, no division).
  void addMultipliersToLinearTerms(const Qp& qp) {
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
  /// The largest violations of the iterate's bounds over all rows, found by a scan: of a hard
  /// bound (a KKT residual) and of a soft one (reported). The KKT report takes them from the
  /// last scan when z has not moved since, else scans the returned z.
  struct BoundViolation {
    Scalar hard = 0, soft = 0;
  };
  /// Scans every row not in the working set for the largest violation (see solve, step 3), and
  /// every row for `violation`.
  int mostViolatedRow(const Qp& qp, const SolverSettings<Scalar>& settings, Scalar& sigma,
                      BoundViolation& violation) const;
  /// Steps 1-2 of solve, warm: the previous working set's rows (those with a finite bound),
  /// re-factored in row order with their responses computed kBatch at a time; dependent rows are
  /// left out. start_value[i]: working-set row i's value at z(lambda_0), the start's multipliers.
  /// When the rows fit one sweep those values come from the sweep itself (adjointStartTerms) and
  /// z_ is left stale (z_exact_ false); otherwise z_ = z(lambda_0) by a pass, read at the rows.
  void factorWarmStart(const Qp& qp, const SolverSettings<Scalar>& settings, Scalar* start_value);
  /// For the one-sweep warm start: qx_, ru_ = the start's linear terms plus W t0 (t0 the free
  /// trajectory: u = 0 from x0 through the affine terms, W the cost's Hessian), and value[c] =
  /// candidate c's row value on t0. Then a row's value at z(lambda_0) is value[c] + Y_c' (qx_, ru_)
  /// with Y_c its unit response (the condensed inverse Hessian is symmetric): no pass for z.
  void adjointStartTerms(const Qp& qp, const std::int16_t* candidate, int count, int input_count,
                         Scalar* value);
  /// z = z(lambda): one full pass with every multiplier as a linear cost.
  void primalFromMultipliers(const Qp& qp, Traj& out);
  /// out = response of z to a unit multiplier on `row` minus sum r_i on the working set rows.
  void directionPass(const Qp& qp, int row, const Scalar* r, bool with_working_set, Traj& out);
  /// out = the response to the multiplier changes delta[i] on rows[i] (one pass).
  void multiplierChangePass(const Qp& qp, const std::int16_t* rows, const Scalar* delta, int count,
                            Traj& out);
  void removeFromWorkingSet(int position, RowStatus new_status, Scalar new_lambda);
  /// One step of iterative refinement: z exactly from the multipliers; if a working-set row
  /// then misses its bound by more than the feasibility tolerance, the working-set multipliers
  /// are corrected by M^-1 (z_W - b_W) and z recomputed (in double the drift of the incremental
  /// steps is far below the tolerance, so the second pass is rarely needed). Returns false when
  /// it changed nothing (z was exact and every working-set row on its bound): the last scan
  /// then still holds.
  bool refine(const Qp& qp, const SolverSettings<Scalar>& settings);
  /// The KKT residuals and counts of the returned point; `scanned`: the bound violations found
  /// by a scan of this very z.
  void computeKkt(const Qp& qp, const BoundViolation& scanned);
  void sanitizeOnFailure();
  SolveStatus finish(const Qp& qp, SolveStatus status, const BoundViolation* scanned = nullptr);

  RiccatiFactorization<Scalar, NX, NU, N> factorization_;
  bool factored_ = false;
  bool has_cross_ = true;                // S != 0 (set by setup)
  Traj z_;                               // current primal iterate
  Traj col_;                             // response to the entering row
  Traj dir_;                             // primal step direction
  Eigen::Matrix<Scalar, NX, N + 1> qx_;  // linear-term scratch for a pass
  Eigen::Matrix<Scalar, NU, N> ru_;
  Eigen::Matrix<Scalar, NU, N> d_scratch_;
  Scalar lambda_[kRows];
  RowStatus status_[kRows];
  // Per row: bits 0-2 the status of the last solve before shiftWarmStart; bit 3 the row had
  // lower == upper (in the problem its status is for); bits 4-6 the status the last solve
  // started from (what restoreWarmStart brings back after a failed solve).
  std::uint8_t row_memory_[kRows] = {};
  static constexpr std::uint8_t kEqualityBit = 8;
  bool have_previous_ = false;
  bool prefer_unshifted_ = false;  // the last solve was predicted better without the shift
  // Per bounded state component: how many stages the front of its first held block ran ahead
  // of the shifted guess in the last solve (0: it moved with time); the next shift extends the
  // front by as much (DESIGN.md, "Warm start").
  std::int8_t front_lead_[NXB] = {};
  static constexpr int kMaxFrontLead = 4;  // a wrong extrapolation costs at most this many rows
  std::int16_t working_[MaxActive];        // rows in the working set, in factor order
  PackedCholesky<Scalar, MaxActive> chol_;
  Scalar vec_m_[MaxActive];
  Scalar vec_r_[MaxActive];
  SolveInfo<Scalar> info_;
  bool z_exact_ = false;  // z_ is z(lambda) exactly (no incremental step since)
  // Some state row of the problem being solved is directional (set by validate): the row loops
  // that run every pass keep their one-component form when none is.
  bool any_directional_ = false;
};

// ------------------------------------------------------------------------------------------------

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
bool DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::setup(const Qp& qp) {
  factored_ = factorization_.factor(qp);
  has_cross_ = !qp.s_cross.isZero(Scalar(0));
  clearWarmStart();
  return factored_;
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

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::factorWarmStart(
    const Qp& qp, const SolverSettings<Scalar>& settings, Scalar* start_value) {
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
  constexpr int kRoom = NX * (N + 1);
  constexpr int kMaxCandidates = MaxActive < kRoom ? MaxActive : kRoom;

  if (allInactive()) {  // nothing held at the end of the last solve
    primalFromMultipliers(qp, z_);
    return;
  }

  // Candidates in row order: input rows by stage, then state rows by stage.
  std::int16_t candidate[MaxActive];
  RowStatus candidate_status[MaxActive];
  int count = 0, input_count = 0;
  for (int row = 0; row < kRows; ++row) {
    const RowStatus st = status_[row];
    if (!inWorkingSet(st)) continue;
    const Scalar bound = workingTarget(qp, row);
    status_[row] = RowStatus::kInactive;
    if (!std::isfinite(bound) || count >= kMaxCandidates) continue;  // left out: only a guess
    candidate[count] = static_cast<std::int16_t>(row);
    candidate_status[count] = st;
    input_count += isInputRow(row) ? 1 : 0;
    ++count;
  }
  // One sweep holds every candidate: their values at z(lambda_0) are read off the sweep (one
  // dot product a stage and row) instead of a pass for z(lambda_0). With more sweeps the dot
  // products would cost more than the pass they save.
  const bool adjoint = count > 0 && count <= kBatch;
  Scalar candidate_value[MaxActive];  // candidate c's value at z(lambda_0)
  if (adjoint) {
    adjointStartTerms(qp, candidate, count, input_count, candidate_value);
    z_exact_ = false;  // z_ is still the last solve's
  } else {
    primalFromMultipliers(qp, z_);
    for (int c = 0; c < count; ++c) candidate_value[c] = value(qp, z_, candidate[c]);
  }
  if (count == 0) return;
  // As many responses a sweep as kBatch and the room for their values in dir_.x allow.
  const int per_sweep = kRoom / count < kBatch ? (kRoom / count < 1 ? 1 : kRoom / count) : kBatch;
  std::int16_t working_candidate[MaxActive];  // candidate index of each working-set entry
  typename Factorization::UnitRow unit[kBatch];
  for (int first = 0; first < count; first += per_sweep) {
    const int batch = count - first < per_sweep ? count - first : per_sweep;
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
    int next_input = 0, next_state = input_count;
    // Y_b' (qx_, ru_) over the stages so far, summed stage by stage with the rounding error of
    // each addition carried (Neumaier): the stages' terms are large and of both signs (the pull
    // toward the reference against the free trajectory's cost), their sum a row's offset.
    Scalar adjoint_sum[kBatch] = {};
    Scalar adjoint_carry[kBatch] = {};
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
      for (int b = 0; b < batch; ++b) {
        candidate_value[first + b] += adjoint_sum[b] + adjoint_carry[b];
      }
    }
    info_.iterations += batch;
    info_.warm_start_rows += batch;
    ++info_.warm_start_passes;
    // Append the batch's rows one by one, as single passes would have.
    for (int b = 0; b < batch; ++b) {
      const int c = first + b;
      const Scalar* response = values + b * count;
      const int nw = chol_.size();
      const bool stretched = candidate_status[c] == RowStatus::kStretchedUpper ||
                             candidate_status[c] == RowStatus::kStretchedLower;
      const Scalar m_pp =
          -response[c] + (stretched ? Scalar(1) / quadraticWeight(qp, candidate[c]) : Scalar(0));
      for (int i = 0; i < nw; ++i) vec_m_[i] = -response[working_candidate[i]];
      chol_.forwardSolve(vec_m_);
      Scalar schur = m_pp;
      for (int i = 0; i < nw; ++i) schur -= vec_m_[i] * vec_m_[i];
      if (!(schur > settings.dependency_tol * m_pp)) continue;  // dependent: leave it out
      working_[nw] = candidate[c];
      working_candidate[nw] = static_cast<std::int16_t>(c);
      chol_.append(vec_m_, std::sqrt(schur));
      status_[candidate[c]] = candidate_status[c];
    }
  }
  for (int i = 0; i < chol_.size(); ++i) start_value[i] = candidate_value[working_candidate[i]];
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
void DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::changeStretch(const Qp& qp,
                                                                           int position,
                                                                           RowStatus new_status) {
  const int row = working_[position];
  const int n = chol_.size();
  Scalar column[MaxActive];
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
  chol_.append(vec_m_, std::sqrt(schur));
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

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
SolveStatus DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>::solve(
    const Qp& qp, bool warm, const SolverSettings<Scalar>& settings) {
  info_ = SolveInfo<Scalar>{};
  chol_.clear();
  // Bits 4-6 of each row's memory keep the status this solve starts from (restoreWarmStart).
  for (int i = 0; i < kRows; ++i) {
    const auto start = static_cast<std::uint8_t>(warm ? status_[i] : RowStatus::kInactive);
    row_memory_[i] = static_cast<std::uint8_t>((row_memory_[i] & 0x0F) | (start << 4));
  }
  if (!factored_) return finish(qp, SolveStatus::kNumericalFailure);
  if (!validate(qp)) return finish(qp, SolveStatus::kInvalidProblem);

  // 1. Multipliers of the start: saturated soft rows keep their weight, all else zero. A warm
  //    status is dropped when its row changed kind (an equality, e.g. a terminal point, became
  //    an interval, or back): it was a guess for a different bound.
  //    The rows' data is checked here too: every comparison is false for NaN, so a NaN bound or
  //    weight is rejected with lower > upper, an infinite bound on the wrong side and w <= 0.
  bool rows_valid = true;
  const Scalar inf = Inf::infinity();
  auto start_row = [&](int row, Scalar lo, Scalar hi, Scalar w, Scalar w2) {
    // hi - lo >= 0 is false exactly when lo > hi, either is NaN, lo = +inf or hi = -inf (the
    // differences of equal infinities are NaN): one comparison for the three conditions.
    rows_valid &= (hi - lo >= Scalar(0)) & (w > Scalar(0));
    lambda_[row] = Scalar(0);
    const bool equality = lo == hi;
    const bool kind_changed = equality != isEquality(row);
    setEquality(row, equality);
    if (status_[row] == RowStatus::kInactive) return;  // nearly every row: nothing to carry
    if (!warm || kind_changed) {
      status_[row] = RowStatus::kInactive;
      return;
    }
    // A saturated status needs a pure L1 penalty, a stretched one an L2 part.
    const bool quadratic = std::isfinite(w) && w2 > Scalar(0);
    const RowStatus prior = status_[row];
    if (((prior == RowStatus::kSaturatedUpper || prior == RowStatus::kSaturatedLower) &&
         quadratic) ||
        ((prior == RowStatus::kStretchedUpper || prior == RowStatus::kStretchedLower) &&
         !quadratic)) {
      status_[row] = RowStatus::kInactive;
    }
    const RowStatus st = status_[row];
    if (st == RowStatus::kSaturatedUpper || st == RowStatus::kSaturatedLower) {
      const bool upper_side = st == RowStatus::kSaturatedUpper;
      if (std::isfinite(w) && std::isfinite(upper_side ? hi : lo)) {
        lambda_[row] = upper_side ? w : -w;
      } else {
        status_[row] = RowStatus::kInactive;
      }
    }
  };
  {
    int row = 0;
    for (int k = 0; k < N; ++k) {
      for (int i = 0; i < NU; ++i, ++row) {
        start_row(row, qp.u_lower(i, k), qp.u_upper(i, k), inf, Scalar(0));
      }
    }
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < NXB; ++j, ++row) {
        start_row(row, qp.x_lower(j, k), qp.x_upper(j, k), qp.x_soft_weight(j, k),
                  qp.x_soft_quadratic[j]);
      }
    }
  }
  if (!rows_valid) return finish(qp, SolveStatus::kInvalidProblem);

  // 2. Warm start: factor the previous working set, solve for its multipliers, and drop rows
  //    whose multiplier leaves its box until the start is dual feasible. (Cold: z = z(lambda_0).)
  if (!warm) {
    primalFromMultipliers(qp, z_);
  } else {
    Scalar start_value[MaxActive];  // working-set row i's value at z(lambda_0)
    factorWarmStart(qp, settings, start_value);
    for (int guard = 0; guard <= MaxActive && chol_.size() > 0; ++guard) {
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
        const Scalar excess = vec_r_[i] < lo_box   ? lo_box - vec_r_[i]
                              : vec_r_[i] > hi_box ? vec_r_[i] - hi_box
                                                   : Scalar(0);
        if (excess > worst_excess) {
          worst_excess = excess;
          worst = i;
        }
      }
      if (worst < 0) break;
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
      const bool past_low =
          vec_r_[worst] < lo_box && lo_box == -weight && vec_r_[worst] > -2 * weight;
      const bool past_high =
          vec_r_[worst] > hi_box && hi_box == weight && vec_r_[worst] < 2 * weight;
      if (pure_l1 && (past_low || past_high)) {
        const Scalar lambda_s = past_high ? weight : -weight;
        Scalar column[MaxActive];
        chol_.productColumn(worst, column);
        for (int i = 0; i < chol_.size(); ++i) start_value[i] -= lambda_s * column[i];
        removeFromWorkingSet(
            worst, past_high ? RowStatus::kSaturatedUpper : RowStatus::kSaturatedLower, lambda_s);
        z_exact_ = false;  // z_ (if a pass made it) is z(lambda_0) without this multiplier
      } else {
        removeFromWorkingSet(worst, RowStatus::kInactive, Scalar(0));
      }
      for (int i = worst; i < chol_.size(); ++i) start_value[i] = start_value[i + 1];
    }
    for (int i = 0; i < chol_.size(); ++i) lambda_[working_[i]] = vec_r_[i];
    // z(lambda): unless nothing was kept and z_ already is z(lambda_0).
    if (chol_.size() > 0 || !z_exact_) primalFromMultipliers(qp, z_);
  }

  // 3. Main loop: pick the worst KKT violation, move its multiplier until the bound holds.
  //    `refined`: z and the working-set multipliers were recomputed exactly since the last step
  //    (the incremental updates drift, most in float); optimality is only declared then.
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

    // The bound the row is moved onto, and the box its multiplier may move in.
    const RowStatus start_status = status_[p];
    const bool to_upper = (start_status == RowStatus::kInactive)
                              ? (sigma > 0)
                              : (start_status == RowStatus::kSaturatedUpper);
    const Scalar target = to_upper ? upper(qp, p) : lower(qp, p);
    const Scalar w_p = softWeight(qp, p);
    const bool equality_p = lower(qp, p) == upper(qp, p);

    if (info_.iterations >= settings.max_iterations) {
      return finish(qp, SolveStatus::kIterationLimit);
    }
    directionPass(qp, p, nullptr, false, col_);
    ++info_.iterations;
    ++info_.entering_rows;
    const Scalar m_pp_bare = -value(qp, col_, p);
    // With an L2 part p does not saturate at its L1 weight: from there on it is stretched, its
    // target moves by w1 / w2 and its diagonal in M gains 1 / w2 (see workingTarget).
    const Scalar w2_p = quadraticWeight(qp, p);
    bool p_stretched = false;

    // Inner loop: full step (p joins), partial step (a working row leaves or changes between
    // held and stretched), or p saturates (pure L1) or becomes stretched (with an L2 part).
    // A partial step moves the multipliers only: the next step of p needs p's own value, and
    // that moves at a known rate (below). The iterate follows once p is done, in one pass over
    // the multipliers' changes, instead of a direction pass for every partial step
    // (`z_deferred`).
    bool done_with_p = false;
    bool z_deferred = false;  // z_ lags the multipliers since a partial step
    Scalar v_p = 0;           // then: p's value at the multipliers
    // The rows whose multipliers may move while z_ lags (p and the working set of the first
    // partial step: the set only shrinks until p is done) and their multipliers at z_.
    std::int16_t lag_rows[MaxActive + 1];
    Scalar lag_lambda[MaxActive + 1];
    int lag_count = 0;
    while (!done_with_p) {
      const int nw = chol_.size();
      for (int i = 0; i < nw; ++i) vec_m_[i] = -value(qp, col_, working_[i]);
      chol_.forwardSolve(vec_m_);  // l = L^-1 m
      const Scalar m_pp = m_pp_bare + (p_stretched ? Scalar(1) / w2_p : Scalar(0));
      Scalar schur = m_pp;
      for (int i = 0; i < nw; ++i) schur -= vec_m_[i] * vec_m_[i];
      for (int i = 0; i < nw; ++i) vec_r_[i] = vec_m_[i];
      chol_.backwardSolve(vec_r_);  // r = M^-1 m
      const bool dependent = !(schur > settings.dependency_tol * m_pp);

      // Step limits.
      const Scalar v_now = z_deferred ? v_p : value(qp, z_, p);
      // Stretched, p is done when its violation equals (|lambda| - w1) / w2; the gap shrinks at
      // rate schur (the value moves at the bare rate, the allowed violation grows at 1 / w2).
      const Scalar viol = std::abs(v_now - target) -
                          (p_stretched ? (std::abs(lambda_[p]) - w_p) / w2_p : Scalar(0));
      Scalar t_full = dependent ? Inf::infinity() : (viol > 0 ? viol : Scalar(0)) / schur;
      // p's own multiplier: from 0 it may grow to the weight (or, for an equality, cross to
      // the other side); from saturation it may shrink to zero (equality: to -weight).
      Scalar t_self = Inf::infinity();
      if (std::isfinite(w_p) && !p_stretched) {
        const Scalar end = (sigma > 0) ? w_p : -w_p;
        const Scalar stop = (start_status == RowStatus::kInactive || equality_p) ? end : Scalar(0);
        t_self = (stop - lambda_[p]) / sigma;
        if (t_self < 0) t_self = 0;
      }
      Scalar t_block = Inf::infinity();
      int block = -1;
      Scalar block_value = 0;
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
          block = i;
          block_value = end;
        }
      }
      const Scalar t = t_full < t_self ? (t_full < t_block ? t_full : t_block)
                                       : (t_self < t_block ? t_self : t_block);
      if (!std::isfinite(t)) return finish(qp, SolveStatus::kInfeasible);

      // What limits the step decides whether p goes on (a blocking row, or p becoming
      // stretched) or is done.
      const bool blocked = t == t_block && block >= 0 && t_block <= t_full && t_block <= t_self;
      const bool self_limited = !blocked && t == t_self && t_self <= t_full;
      const Scalar self_end = (start_status == RowStatus::kInactive || equality_p)
                                  ? ((sigma > 0) ? w_p : -w_p)
                                  : Scalar(0);
      const bool p_goes_on = blocked || (self_limited && w2_p > Scalar(0) && self_end != Scalar(0));

      // The step: multipliers, then the iterate.
      if (info_.iterations + deferred_steps >= settings.max_iterations) {
        return finish(qp, SolveStatus::kIterationLimit);
      }
      const Scalar step = sigma * t;
      if (t == Scalar(0)) ++info_.zero_steps;
      const bool defer = p_goes_on && (nw > 0 || z_deferred);
      if (defer && !z_deferred) {
        lag_rows[0] = static_cast<std::int16_t>(p);
        lag_lambda[0] = lambda_[p];
        for (int i = 0; i < nw; ++i) {
          lag_rows[i + 1] = working_[i];
          lag_lambda[i + 1] = lambda_[working_[i]];
        }
        lag_count = nw + 1;
      }
      lambda_[p] += step;
      for (int i = 0; i < nw; ++i) lambda_[working_[i]] -= step * vec_r_[i];
      if (nw == 0 && !z_deferred) {
        // No working set: the direction is the response itself (no pass).
        z_.x += step * col_.x;
        z_.u += step * col_.u;
        z_exact_ = false;
      } else if (defer) {
        // Along the direction col_ - sum_i r_i col_(w_i), p's value moves at
        // value(col_, p) - sum_i r_i value(col_(w_i), p) = -m_pp_bare + r'm: the responses
        // are symmetric, value(col_(w_i), p) = value(col_, w_i) = -m_i. That is -(schur -
        // p's stretch diagonal).
        const Scalar rate = -(schur - (m_pp - m_pp_bare));
        v_p = v_now + step * rate;
        z_deferred = true;
        z_exact_ = false;
        ++deferred_steps;
      } else if (z_deferred) {
        // p is done: the iterate follows every multiplier change since it lagged, in one pass
        // (z is linear in the multipliers).
        for (int i = 0; i < lag_count; ++i) lag_lambda[i] = lambda_[lag_rows[i]] - lag_lambda[i];
        multiplierChangePass(qp, lag_rows, lag_lambda, lag_count, dir_);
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

      if (blocked) {
        const int row = working_[block];
        const RowStatus st = status_[row];
        const bool stretched = st == RowStatus::kStretchedUpper || st == RowStatus::kStretchedLower;
        lambda_[row] = block_value;
        ++info_.drops;
        if (stretched) {
          // Back to its L1 weight: held at the bound again.
          changeStretch(qp, block,
                        st == RowStatus::kStretchedUpper ? RowStatus::kUpper : RowStatus::kLower);
          continue;
        }
        if (block_value != Scalar(0) && quadraticWeight(qp, row) > Scalar(0)) {
          changeStretch(qp, block,
                        block_value > 0 ? RowStatus::kStretchedUpper : RowStatus::kStretchedLower);
          continue;
        }
        RowStatus next = RowStatus::kInactive;
        if (block_value != Scalar(0)) {
          next = block_value > 0 ? RowStatus::kSaturatedUpper : RowStatus::kSaturatedLower;
        }
        removeFromWorkingSet(block, next, block_value);
        continue;  // same p, smaller working set
      }
      if (self_limited) {
        // p's multiplier reached the end of its box without the bound being met.
        const Scalar end = self_end;
        if (w2_p > Scalar(0) && end != Scalar(0)) {
          lambda_[p] = end;
          p_stretched = true;  // keeps moving, now past its bound
          continue;
        }
        lambda_[p] = end;
        status_[p] = end == Scalar(0) ? RowStatus::kInactive
                     : end > 0        ? RowStatus::kSaturatedUpper
                                      : RowStatus::kSaturatedLower;
        done_with_p = true;
        continue;
      }
      // Full step: p is on its bound and joins the working set.
      if (nw >= MaxActive) return finish(qp, SolveStatus::kWorkingSetFull);
      working_[nw] = static_cast<std::int16_t>(p);
      chol_.append(vec_m_, std::sqrt(schur));
      status_[p] = p_stretched
                       ? (to_upper ? RowStatus::kStretchedUpper : RowStatus::kStretchedLower)
                       : (to_upper ? RowStatus::kUpper : RowStatus::kLower);
      done_with_p = true;
    }
  }
}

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
    Scalar unused_sigma = 0;
    mostViolatedRow(qp, SolverSettings<Scalar>{}, unused_sigma, rescanned);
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
  int saturated = 0, active_u = 0, active_x = 0;
  // Dual feasibility, complementarity and the counts of a row with a multiplier.
  auto account_multiplier = [&](int row, Scalar lam, Scalar above, Scalar below, Scalar w) {
    const RowStatus row_status = status_[row];
    Scalar dual = 0, comp = 0;
    if (row_status == RowStatus::kStretchedUpper || row_status == RowStatus::kStretchedLower) {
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
      if (row_status == RowStatus::kSaturatedUpper || row_status == RowStatus::kSaturatedLower) {
        ++saturated;
      }
    }
    if (dual > kkt.dual) kkt.dual = dual;
    if (comp > kkt.complementarity) kkt.complementarity = comp;
    if (isInputRow(row)) {
      ++active_u;
    } else {
      ++active_x;
    }
  };
  // Primal feasibility from the scan of this z; the rest only where a multiplier is (few rows).
  kkt.primal = scanned.hard > 0 ? scanned.hard : Scalar(0);
  const Scalar soft_violation = scanned.soft > 0 ? scanned.soft : Scalar(0);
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
  VecX pi = qp.p_terminal.lazyProduct(z_.x.col(N)) + qp.q_linear.col(N);
  add_state_multipliers(N, pi);
  for (int k = N - 1; k >= 0; --k) {
    VecU res = qp.r_weight.lazyProduct(z_.u.col(k)) + qp.r_linear.col(k) +
               Eigen::Map<const VecU>(lambda_ + k * NU);
    if (has_cross_) res.noalias() += qp.s_cross.lazyProduct(z_.x.col(k));
    factorization_.addBTransposeTimes(pi, res);
    const Scalar m = res.cwiseAbs().maxCoeff();
    if (m > kkt.stationarity) kkt.stationarity = m;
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
  info_.kkt = kkt;
  info_.saturated_soft = saturated;
  info_.active_input_bounds = active_u;
  info_.active_state_bounds = active_x;
  info_.max_soft_violation = soft_violation > 0 ? soft_violation : Scalar(0);
}

}  // namespace airtube::solver
