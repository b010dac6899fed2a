#pragma once
/// @file
/// Dual active-set solver for OcpQp with a fixed Riccati factorisation and a Schur complement on
/// the active bounds: what it promises. See DESIGN.md beside this file for the method and its
/// cost. The definitions are in the `dual_active_set_*_impl.hpp` headers, gathered by
/// dual_active_set_impl.hpp; only the units that instantiate a size (and the tests) include it.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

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
[[nodiscard]] inline bool inWorkingSet(RowStatus st) {
  return st == RowStatus::kUpper || st == RowStatus::kLower || st == RowStatus::kStretchedUpper ||
         st == RowStatus::kStretchedLower;
}
/// Statuses of soft rows violated past their bound (saturated or stretched).
[[nodiscard]] inline bool isStretched(RowStatus st) {
  return st == RowStatus::kStretchedUpper || st == RowStatus::kStretchedLower;
}
[[nodiscard]] inline bool isSaturated(RowStatus st) {
  return st == RowStatus::kSaturatedUpper || st == RowStatus::kSaturatedLower;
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
  using Settings = SolverSettings<Scalar>;
  static constexpr int kInputRows = N * NU;
  static constexpr int kRows = N * NU + N * NXB;

  /// Factors A, B, Q, R, S, P. Call again whenever they change; q, r, c, x0 and bounds may change
  /// freely between solves. Returns false on a non-positive-definite R + B'PB.
  [[nodiscard]] bool setup(const Qp& qp);

  /// Solves qp (whose matrices must be those given to setup). With `warm`, starts from the row
  /// statuses left by the last solve (or by shiftWarmStart); otherwise from no active bound.
  /// Whatever it returns, solution() is finite (zeros after a failure) and info() says how it
  /// ended; only kOptimal certifies the KKT residuals in info().kkt.
  [[nodiscard]] SolveStatus solve(const Qp& qp, bool warm, const Settings& settings = {});

  /// Prepares the warm start of the next MPC problem (which starts one period later): every row
  /// status moves one stage earlier (the last stage keeps its own), unless the last solve's
  /// active set stayed where it was in the horizon rather than moving with time (a terminal
  /// point, the tube's floor near the horizon's end); then the statuses stay as they are. The
  /// solver learns which of the two guesses was right from each solve (DESIGN.md, "Warm start").
  void shiftWarmStart();
  /// After a solve that did not end optimal: the row statuses it started from come back, so
  /// the next warm start is the last good guess (shifted on) rather than the failed iterate.
  void restoreWarmStart();
  void clearWarmStart();

  [[nodiscard]] const Traj& solution() const { return z_; }
  [[nodiscard]] const SolveInfo<Scalar>& info() const { return info_; }
  /// Multiplier of a row: > 0 pushes down from the upper bound, < 0 up from the lower.
  [[nodiscard]] Scalar multiplier(int row) const { return lambda_[row]; }
  [[nodiscard]] RowStatus rowStatus(int row) const { return status_[row]; }
  [[nodiscard]] const RiccatiFactorization<Scalar, NX, NU, N>& factorization() const {
    return factorization_;
  }
  /// Stage of a row (inputs 0..N-1, states 1..N).
  [[nodiscard]] static int rowStage(int row) {
    return row < kInputRows ? row / NU : 1 + (row - kInputRows) / NXB;
  }

 private:
  using Inf = std::numeric_limits<Scalar>;
  /// The row moving onto its bound in the main loop (solve, step 3) and what it carries from
  /// one step to the next (dual_active_set_solve_impl.hpp).
  struct EnteringRow;
  /// The length of one step along the entering row's direction and what limits it.
  struct StepLimit;
  /// The largest violations of the iterate's bounds over all rows, found by a scan: of a hard
  /// bound (a KKT residual) and of a soft one (reported). The KKT report takes them from the
  /// last scan when z has not moved since, else scans the returned z.
  struct BoundViolation {
    Scalar hard = 0, soft = 0;
  };

  // --- the rows' data (dual_active_set_rows_impl.hpp) -----------------------------------------
  [[nodiscard]] static bool isInputRow(int row) { return row < kInputRows; }
  [[nodiscard]] static int stateRow(int stage, int component) {
    return kInputRows + (stage - 1) * NXB + component;
  }
  [[nodiscard]] Scalar lower(const Qp& qp, int row) const;
  [[nodiscard]] Scalar upper(const Qp& qp, int row) const;
  [[nodiscard]] Scalar softWeight(const Qp& qp, int row) const;
  /// L2 weight of a row's violation (0 for input rows, hard rows and rows without one).
  [[nodiscard]] Scalar quadraticWeight(const Qp& qp, int row) const;
  [[nodiscard]] static Scalar value(const Qp& qp, const Traj& t, int row);
  /// The row's gradient times coeff added to the linear terms of a pass (ru_ or qx_).
  void addLinear(const Qp& qp, int row, Scalar coeff);
  /// Calls visit(component, coefficient) for each term of state row j at the stage whose
  /// column of x_row_coeff is `col` = (k - 1) NXB + j: one term with coefficient 1 for a plain
  /// row, up to kMaxRowTerms for a directional one.
  template <typename Visit>
  static void forEachRowTerm(const Qp& qp, int j, int col, Visit visit);
  /// State row j's value at one stage's state x (a column view).
  template <typename Col>
  [[nodiscard]] static Scalar stateRowValue(const Qp& qp, int j, int col, const Col& x);
  /// x += coeff g_jk: the row's gradient, scaled (a multiplier acting as a linear cost). `x` is a
  /// column view of a linear-term matrix.
  template <typename Col>
  static void addStateRowTerm(const Qp& qp, int j, int col, Scalar coeff, Col x);
  /// The value a working-set row is held at: its bound, or for a stretched row its bound moved
  /// by w1 / w2 (so that value - bound = (|lambda| - w1) / w2 with the 1 / w2 on M's diagonal).
  [[nodiscard]] Scalar workingTarget(const Qp& qp, int row) const;
  /// What a working-set row adds to the diagonal of M: 1 / w2 when stretched, else 0.
  [[nodiscard]] Scalar workingDiagonal(const Qp& qp, int row) const;
  /// The interval a working-set row's multiplier may take: [0, w] held at its upper bound,
  /// [-w, 0] at its lower, [-w, w] for an equality (w = soft weight, +inf if hard); stretched:
  /// [w, inf) above, (-inf, -w] below.
  void multiplierBox(const Qp& qp, int row, Scalar& lo_box, Scalar& hi_box) const;
  /// Every number of m is finite. x * 0 is 0 for every finite x and NaN for NaN and +-inf: one
  /// sum checks a whole matrix (two operations a number, vectorised; allFinite() takes twice
  /// that).
  template <typename Derived>
  [[nodiscard]] static bool allFiniteQuick(const Eigen::MatrixBase<Derived>& m) {
    return (m.array() * Scalar(0)).sum() == Scalar(0);
  }
  /// The problem's vectors, indices and row coefficients are usable (the bounds are checked by
  /// startMultipliers, where they are read anyway).
  [[nodiscard]] bool validate(const Qp& qp);
  /// Scans every row not in the working set for the largest violation (see solve, step 3), and
  /// every row for `violation`. Returns the row, -1 when none is violated.
  [[nodiscard]] int mostViolatedRow(const Qp& qp, const Settings& settings, Scalar& sigma,
                                    BoundViolation& violation) const;

  // --- Riccati passes (dual_active_set_passes_impl.hpp) ---------------------------------------
  /// qx_ += lambda on state rows, ru_ += lambda on input rows (stage by stage, no division).
  void addMultipliersToLinearTerms(const Qp& qp);
  /// z = z(lambda): one full pass with every multiplier as a linear cost.
  void primalFromMultipliers(const Qp& qp, Traj& out);
  /// out = response of z to a unit multiplier on `row` minus sum r_i on the working set rows.
  void directionPass(const Qp& qp, int row, const Scalar* r, bool with_working_set, Traj& out);
  /// out = the response to the multiplier changes delta[i] on rows[i] (one pass).
  void multiplierChangePass(const Qp& qp, const std::int16_t* rows, const Scalar* delta, int count,
                            Traj& out);

  // --- the working set (dual_active_set_working_set_impl.hpp) ---------------------------------
  void removeFromWorkingSet(int position, RowStatus new_status, Scalar new_lambda);
  /// A working-set row that changes between held at its bound and stretched past it (its
  /// multiplier reached the L1 weight): its column of M is rebuilt from the factor (M = L L'),
  /// the row removed and appended again with the new diagonal. O(|W|^2), no pass.
  void changeStretch(const Qp& qp, int position, RowStatus new_status);
  /// One step of iterative refinement: z exactly from the multipliers; if a working-set row
  /// then misses its bound by more than the feasibility tolerance, the working-set multipliers
  /// are corrected by M^-1 (z_W - b_W) and z recomputed (in double the drift of the incremental
  /// steps is far below the tolerance, so the second pass is rarely needed). Returns false when
  /// it changed nothing (z was exact and every working-set row on its bound): the last scan
  /// then still holds.
  [[nodiscard]] bool refine(const Qp& qp, const Settings& settings);

  // --- the warm start (dual_active_set_warm_start_impl.hpp) -----------------------------------
  /// Step 2 of solve, warm: factorWarmStart, then the working set's multipliers, dropping rows
  /// whose multiplier leaves its box until the start is dual feasible; then z = z(lambda).
  void warmStart(const Qp& qp, const Settings& settings);
  /// The previous working set's rows (those with a finite bound), re-factored in row order with
  /// their responses computed kBatch at a time; dependent rows are left out. start_value[i]:
  /// working-set row i's value at z(lambda_0), the start's multipliers. When the rows fit one
  /// sweep those values come from the sweep itself (adjointStartTerms) and z_ is left stale
  /// (z_exact_ false); otherwise z_ = z(lambda_0) by a pass, read at the rows.
  void factorWarmStart(const Qp& qp, const Settings& settings, Scalar* start_value);
  /// The rows the last solve held, and what the warm start learns of them.
  struct WarmCandidates;
  /// The rows the last solve held, in row order, taken out of the working set: those with a
  /// finite target become candidates.
  void collectWarmCandidates(const Qp& qp, WarmCandidates& w);
  /// For the one-sweep warm start: qx_, ru_ = the start's linear terms plus W t0 (t0 the free
  /// trajectory: u = 0 from x0 through the affine terms, W the cost's Hessian), and value[c] =
  /// candidate c's row value on t0. Then a row's value at z(lambda_0) is value[c] + Y_c' (qx_, ru_)
  /// with Y_c its unit response (the condensed inverse Hessian is symmetric): no pass for z.
  void adjointStartTerms(const Qp& qp, const std::int16_t* candidate, int count, int input_count,
                         Scalar* value);
  /// One sweep: the unit responses of candidates first .. first + batch - 1, their values at
  /// every candidate into dir_.x (response b at candidate i: b * count + i).
  void sweepWarmCandidates(const Qp& qp, WarmCandidates& w, int first, int batch);
  /// Appends candidate c to the working set with its response (its values at the candidates)
  /// unless it depends on the rows already there.
  void appendWarmCandidate(const Qp& qp, const Settings& settings, WarmCandidates& w, int c,
                           const Scalar* response);
  /// One round of the dual-feasibility repair: the working set's multipliers into vec_r_ and the
  /// position whose multiplier is farthest outside its box (-1 when none is).
  [[nodiscard]] int worstStartMultiplier(const Qp& qp, const Scalar* start_value);
  /// Takes the row at `position` out of the warm start: saturated when its multiplier is only
  /// just past its L1 weight, else inactive; start_value follows.
  void dropFromWarmStart(const Qp& qp, int position, Scalar* start_value);
  /// shiftWarmStart on the rows first .. first + count - 1, stages of `stride` rows (inputs or
  /// bounded states): each row's stage takes the next stage's status when `shift`, the last
  /// stage keeps its own.
  void shiftRowBlock(int first, int count, int stride, bool shift);
  /// No row has a status other than inactive (the usual cruise step): nothing to carry.
  [[nodiscard]] bool allInactive() const;
  /// After an optimal solve that followed shiftWarmStart: which guess predicted it better.
  void learnShiftPreference();
  void learnFrontLeads();
  void extendHeldFronts();
  [[nodiscard]] static bool isHeld(RowStatus st) {
    return st == RowStatus::kUpper || st == RowStatus::kLower;
  }
  /// The first stage (1..N) at which component j's row is held, 0 if none.
  [[nodiscard]] int firstHeldStage(int j) const;
  [[nodiscard]] bool isEquality(int row) const { return (row_memory_[row] & kEqualityBit) != 0; }
  void setEquality(int row, bool equality);
  [[nodiscard]] RowStatus previousStatus(int row) const {
    return static_cast<RowStatus>(row_memory_[row] & 7);
  }
  [[nodiscard]] RowStatus startStatus(int row) const {
    return static_cast<RowStatus>((row_memory_[row] >> 4) & 7);
  }

  // --- the solve in steps (dual_active_set_solve_impl.hpp) ------------------------------------
  /// Bits 4-6 of each row's memory keep the status this solve starts from (restoreWarmStart).
  void rememberStartStatuses(bool warm);
  /// Step 1: the multipliers of the start (saturated soft rows keep their weight, all else zero)
  /// and the rows' data checked. Returns false on an invalid bound or weight.
  [[nodiscard]] bool startMultipliers(const Qp& qp, bool warm);
  /// Step 1 for one row with bounds lo, hi and weights w, w2. Returns false if they are invalid.
  [[nodiscard]] bool startRow(int row, Scalar lo, Scalar hi, Scalar w, Scalar w2, bool warm);
  /// Step 3: the main loop, until optimal or a failure. Returns through finish.
  [[nodiscard]] SolveStatus iterate(const Qp& qp, const Settings& settings);
  /// Step 3 for one violated row p: its bound, box and response (one direction pass).
  void beginEntering(const Qp& qp, int p, Scalar sigma, EnteringRow& e);
  /// Moves p's multiplier until p is on its bound, saturated or blocked for good. Returns false
  /// when the solve must end, with the status in `ending`.
  [[nodiscard]] bool enterRow(const Qp& qp, const Settings& settings, EnteringRow& e,
                              int& deferred_steps, SolveStatus& ending);
  /// The next step's length: p's own limits against the working set's blocking rows.
  [[nodiscard]] StepLimit stepLimit(const Qp& qp, const Settings& settings, const EnteringRow& e);
  /// Moves the multipliers (and the iterate, now or deferred) by one step.
  void takeStep(const Qp& qp, EnteringRow& e, const StepLimit& s, int& deferred_steps);
  /// A working-set row reached the end of its box: it leaves, saturates or changes stretch.
  void releaseBlockingRow(const Qp& qp, const StepLimit& s);
  /// p's multiplier reached the end of its box. Returns true when p is done with.
  [[nodiscard]] bool settleAtOwnLimit(EnteringRow& e, const StepLimit& s);

  // --- the ending and the KKT report (dual_active_set_kkt_impl.hpp) ---------------------------
  /// The KKT residuals and counts of the returned point; `scanned`: the bound violations found
  /// by a scan of this very z.
  void computeKkt(const Qp& qp, const BoundViolation& scanned);
  /// Dual feasibility, complementarity and the counts: every row with a multiplier.
  void accountMultipliers(const Qp& qp, KktResiduals<Scalar>& kkt);
  /// Stationarity in u, with the costates of the dynamics computed backwards. Flattened: the
  /// products with A' and B' it calls at every stage are small enough that a call each costs
  /// more than the product, and inlining them into this one function keeps the Riccati passes,
  /// which call them too, as they are.
  [[nodiscard, gnu::flatten]] Scalar stationarityResidual(const Qp& qp) const;
  void sanitizeOnFailure();
  [[nodiscard]] SolveStatus finish(const Qp& qp, SolveStatus status,
                                   const BoundViolation* scanned = nullptr);

  RiccatiFactorization<Scalar, NX, NU, N> factorization_;
  bool factored_ = false;
  bool has_cross_ = true;                // S != 0 (set by setup)
  Traj z_;                               // current primal iterate
  Traj col_;                             // response to the entering row
  Traj dir_;                             // primal step direction
  Eigen::Matrix<Scalar, NX, N + 1> qx_;  // linear-term scratch for a pass
  Eigen::Matrix<Scalar, NU, N> ru_;
  Eigen::Matrix<Scalar, NU, N> d_scratch_;
  Scalar lambda_[std::size_t{kRows}];
  RowStatus status_[std::size_t{kRows}];
  // Per row: bits 0-2 the status of the last solve before shiftWarmStart; bit 3 the row had
  // lower == upper (in the problem its status is for); bits 4-6 the status the last solve
  // started from (what restoreWarmStart brings back after a failed solve).
  std::uint8_t row_memory_[std::size_t{kRows}] = {};
  static constexpr std::uint8_t kEqualityBit = 8;
  bool have_previous_ = false;
  bool prefer_unshifted_ = false;  // the last solve was predicted better without the shift
  // Per bounded state component: how many stages the front of its first held block ran ahead
  // of the shifted guess in the last solve (0: it moved with time); the next shift extends the
  // front by as much (DESIGN.md, "Warm start").
  std::int8_t front_lead_[std::size_t{NXB}] = {};
  static constexpr int kMaxFrontLead = 4;  // a wrong extrapolation costs at most this many rows
  std::int16_t working_[std::size_t{MaxActive}];  // rows in the working set, in factor order
  PackedCholesky<Scalar, MaxActive> chol_;
  Scalar vec_m_[std::size_t{MaxActive}];
  Scalar vec_r_[std::size_t{MaxActive}];
  SolveInfo<Scalar> info_;
  bool z_exact_ = false;  // z_ is z(lambda) exactly (no incremental step since)
  // Some state row of the problem being solved is directional (set by validate): the row loops
  // that run every pass keep their one-component form when none is.
  bool any_directional_ = false;
};

}  // namespace airtube::solver
