#pragma once
/// @file
/// Riccati recursion for the equality-constrained (dynamics only) optimal-control problem.
///
/// The factorisation depends only on A, B, Q, R, S, P, so with a time-invariant model it is
/// computed once (`factor`) and every later solve is a pair of vector passes (`solve`):
/// O(N (NX^2 + NX NU)) each. The value-function Hessians P_k are kept in packed symmetric form
/// (NX (NX + 1) / 2 numbers a stage) because they are only needed for P_{k+1} c_k.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>

#include "airtube/firmware/solver/fixed_sparse.hpp"
#include "airtube/firmware/solver/ocp_qp.hpp"
#include "airtube/firmware/solver/row_compact.hpp"

namespace airtube::solver {

template <typename Scalar, int NX, int NU, int N>
class RiccatiFactorization {
 public:
  using MatX = Eigen::Matrix<Scalar, NX, NX>;
  using MatU = Eigen::Matrix<Scalar, NU, NU>;
  using MatUX = Eigen::Matrix<Scalar, NU, NX>;
  /// K_k by rows (Eigen wants a single column stored by columns).
  using GainMatrix = Eigen::Matrix<Scalar, NU, NX, NX == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
  using VecX = Eigen::Matrix<Scalar, NX, 1>;
  using VecU = Eigen::Matrix<Scalar, NU, 1>;
  using Traj = Trajectory<Scalar, NX, NU, N>;
  static constexpr int kPacked = NX * (NX + 1) / 2;

  /// Factors the problem's matrices. Returns false if some R + B'P B is not positive definite
  /// or a value is not finite.
  template <int NXB>
  [[nodiscard]] bool factor(const OcpQp<Scalar, NX, NU, N, NXB>& qp) {
    a_ = qp.a;
    // A's gathered form pays off when its rows and columns hold at most two off-diagonal
    // entries each and at most a quarter of its entries are nonzero: each gathered entry costs
    // an index load, a dense product is vectorised (the quadcopter's A: 8 off-diagonal entries
    // of 132, one a row). B is kept by its nonzero rows, which costs nothing when it has none to
    // leave out.
    use_sparse_a_ = a_sparse_.assign(qp.a) && 4 * a_sparse_.nonzeros() <= NX * NX;
    b_rows_.assign(qp.b);
    const auto& b = qp.b;
    q_fits_ = q_sparse_.assign(qp.q_weight);
    MatX p_next = qp.p_terminal;
    // Plain coefficient loops, not Eigen product expressions: this runs once per route, so its
    // speed does not matter, and Eigen's fixed-size products and LLT were more than half of the
    // solver's compile time (every size, every build). The order of every sum is fixed here, so
    // host and flight computer compute the same gains.
    Eigen::Matrix<Scalar, NU, NX> bt_p;  // B' P_{k+1}
    MatX p_a;                            // P_{k+1} A
    MatU re;                             // R + B' P_{k+1} B, then its Cholesky factor (lower)
    MatUX cross;                         // S + B' P_{k+1} A
    for (int k = N - 1; k >= 0; --k) {
      storePacked(k, p_next);  // P_{k+1}
      for (int i = 0; i < NU; ++i) {
        for (int j = 0; j < NX; ++j) {
          Scalar sum = Scalar(0);
          for (int t = 0; t < NX; ++t) sum += b(t, i) * p_next(t, j);
          bt_p(i, j) = sum;
        }
      }
      for (int i = 0; i < NU; ++i) {
        for (int j = 0; j < NU; ++j) {
          Scalar sum = qp.r_weight(i, j);
          for (int t = 0; t < NX; ++t) sum += bt_p(i, t) * b(t, j);
          re(i, j) = sum;
        }
        for (int j = 0; j < NX; ++j) {
          Scalar sum = qp.s_cross(i, j);
          for (int t = 0; t < NX; ++t) sum += bt_p(i, t) * a_(t, j);
          cross(i, j) = sum;
        }
      }
      if (!choleskyInPlace(re)) return false;
      // The explicit inverse (NU x NU) turns every later pass's two triangular solves into one
      // small product; R + B'PB is well conditioned here (R positive definite).
      invertFromCholesky(re, re_inverse_[k]);
      for (int i = 0; i < NU; ++i) {
        for (int j = 0; j < NX; ++j) {
          Scalar sum = Scalar(0);
          for (int t = 0; t < NU; ++t) sum += re_inverse_[k](i, t) * cross(t, j);
          if (!std::isfinite(sum)) return false;
          gain_[k](i, j) = -sum;
        }
      }
      // P_k = Q + A' P_{k+1} A + cross' K_k, kept exactly symmetric.
      for (int i = 0; i < NX; ++i) {
        for (int j = 0; j < NX; ++j) {
          Scalar sum = Scalar(0);
          for (int t = 0; t < NX; ++t) sum += p_next(i, t) * a_(t, j);
          p_a(i, j) = sum;
        }
      }
      MatX p_k;
      for (int i = 0; i < NX; ++i) {
        for (int j = 0; j < NX; ++j) {
          Scalar sum = qp.q_weight(i, j);
          for (int t = 0; t < NX; ++t) sum += a_(t, i) * p_a(t, j);
          for (int t = 0; t < NU; ++t) sum += cross(t, i) * gain_[k](t, j);
          p_k(i, j) = sum;
        }
      }
      for (int i = 0; i < NX; ++i) {
        for (int j = 0; j <= i; ++j) {
          const Scalar mean = Scalar(0.5) * (p_k(i, j) + p_k(j, i));
          if (!std::isfinite(mean)) return false;
          p_next(i, j) = mean;
          p_next(j, i) = mean;
        }
      }
    }
    return true;
  }

  /// Solves the LQ problem with linear terms (qx: column k = q_k, k = 0..N; ru: column k = r_k)
  /// and, when `affine`, the initial state x0 and affine terms c; otherwise both are zero (a
  /// direction). Linear terms beyond stage `last_stage` must be zero: the backward pass starts
  /// there. `d` is scratch of NU x N.
  void solve(const Eigen::Matrix<Scalar, NX, N + 1>& qx, const Eigen::Matrix<Scalar, NU, N>& ru,
             const Eigen::Matrix<Scalar, NX, N>* c, const VecX* x0, int last_stage,
             Eigen::Matrix<Scalar, NU, N>& d, Traj& out) const {
    VecX s = (last_stage >= N) ? VecX(qx.col(N)) : VecX::Zero();
    const int first = last_stage >= N ? N - 1 : last_stage;
    for (int k = N - 1; k > first; --k) d.col(k).setZero();
    for (int k = first; k >= 0; --k) {
      VecX w = s;
      if (c != nullptr) addAffineTerm(k, c->col(k), w);
      VecU g = ru.col(k);
      addBTransposeTimes(w, g);
      d.col(k) = -(re_inverse_[k] * g);
      s = qx.col(k);
      addATransposeTimes(w, s);
      s.noalias() += gain_[k].transpose() * g;
    }
    VecX x = (x0 != nullptr) ? *x0 : VecX::Zero();
    out.x.col(0) = x;
    for (int k = 0; k < N; ++k) {
      const VecU u = gain_[k] * x + d.col(k);
      out.u.col(k) = u;
      VecX next;
      productA(x, next);
      addProductB(u, next);
      if (c != nullptr) next += c->col(k);
      out.x.col(k + 1) = next;
      x = next;
    }
  }

  /// How many unit responses solveUnitBatch computes at once: as many as fit their feedforward
  /// terms (NU each) in one state column (NX), so that a trajectory's x block can hold them.
  static constexpr int kBatch = NX / NU < 1 ? 1 : (NX / NU > 4 ? 4 : NX / NU);

  /// One row's linear term: an input u_k[comp] (k = 0..N-1, coefficient 1) or a state row
  /// sum_t coeff[t] x_k[comps[t]] (k = 1..N; `terms` components, 1 for a plain row).
  struct UnitRow {
    int stage;
    bool input;
    int terms;
    int comps[kMaxRowTerms];
    Scalar coeff[kMaxRowTerms];
  };

  /// The responses of the trajectory (x_0 = 0, c = 0) to a unit linear term on each of `count`
  /// rows (count <= kBatch), in one backward and one forward sweep. (Measured: a sweep with
  /// three right-hand sides costs about three single passes; it saves the per-pass overhead.)
  /// `d_store` is scratch of NU x kBatch numbers per stage: a trajectory's x block when
  /// kBatch NU <= NX, else (kBatch = 1) its u block. After each forward stage,
  /// on_stage(k, U, X) is called with U the inputs of stage k and X the states of stage k + 1
  /// (column b: response to row b).
  template <typename OnStage>
  void solveUnitBatch(const UnitRow* rows, int count, Scalar* d_store, OnStage on_stage) const {
    using MatXB = Eigen::Matrix<Scalar, NX, kBatch>;
    using MatUB = Eigen::Matrix<Scalar, NU, kBatch>;
    int last = 0;
    for (int b = 0; b < count; ++b) last = rows[b].stage > last ? rows[b].stage : last;
    MatXB s = MatXB::Zero();
    auto put_state_terms = [&](int k, MatXB& into) {
      for (int b = 0; b < count; ++b) {
        if (rows[b].input || rows[b].stage != k) continue;
        for (int t = 0; t < rows[b].terms; ++t) into(rows[b].comps[t], b) = rows[b].coeff[t];
      }
    };
    put_state_terms(N, s);
    const int first = last >= N ? N - 1 : last;
    for (int k = N - 1; k > first; --k) Eigen::Map<MatUB>(d_store + k * NU * kBatch).setZero();
    for (int k = first; k >= 0; --k) {
      const MatXB w = s;
      MatUB g = MatUB::Zero();
      for (int b = 0; b < count; ++b) {
        if (rows[b].input && rows[b].stage == k) g(rows[b].comps[0], b) = Scalar(1);
      }
      addBTransposeTimes(w, g);
      Eigen::Map<MatUB>(d_store + k * NU * kBatch).noalias() = -(re_inverse_[k].lazyProduct(g));
      s.setZero();
      put_state_terms(k, s);
      addATransposeTimes(w, s);
      s.noalias() += gain_[k].transpose().lazyProduct(g);
    }
    MatXB x = MatXB::Zero();
    for (int k = 0; k < N; ++k) {
      MatUB u = Eigen::Map<const MatUB>(d_store + k * NU * kBatch);
      u.noalias() += gain_[k].lazyProduct(x);
      MatXB next;
      productA(x, next);
      addProductB(u, next);
      x = next;
      on_stage(k, u, x);
    }
  }

  /// K_k, stored by rows (see gain_).
  const GainMatrix& gain(int k) const { return gain_[k]; }

  /// out += A' v, out += B' v, out = A v, out += B v (v a vector or a block of columns), through
  /// the nonzero lists when they are used; also for the KKT residuals.
  template <typename In, typename Out>
  void addATransposeTimes(const In& v, Out& out) const {
    if (use_sparse_a_) {
      a_sparse_.addTransposeMultiply(v, out);
    } else {
      out.noalias() += a_.transpose().lazyProduct(v);
    }
  }
  template <typename In, typename Out>
  void addBTransposeTimes(const In& v, Out& out) const {
    b_rows_.addTransposeMultiply(v, out);
  }
  template <typename In, typename Out>
  void productA(const In& v, Out& out) const {
    if (use_sparse_a_) {
      a_sparse_.multiply(v, out);
    } else {
      out.noalias() = a_.lazyProduct(v);
    }
  }
  template <typename In, typename Out>
  void addProductB(const In& v, Out& out) const {
    b_rows_.addMultiply(v, out);
  }
  /// out = Q v (Q of the problem given to factor; usually diagonal).
  template <typename Derived>
  void qTimes(const Eigen::MatrixBase<Derived>& v, VecX& out, const MatX& q) const {
    if (q_fits_) {
      q_sparse_.multiply(v, out);
    } else {
      out.noalias() = q.lazyProduct(v);
    }
  }

  /// P_{k+1} unpacked (for tests and diagnostics).
  MatX valueHessian(int k) const {
    MatX p;
    int idx = 0;
    for (int i = 0; i < NX; ++i) {
      for (int j = 0; j <= i; ++j) {
        p(i, j) = packed_[k][idx];
        p(j, i) = packed_[k][idx];
        ++idx;
      }
    }
    return p;
  }

 private:
  /// m = L L' in place (L lower, the upper triangle is left as it was). False when m is not
  /// positive definite or not finite.
  [[nodiscard]] static bool choleskyInPlace(MatU& m) {
    for (int j = 0; j < NU; ++j) {
      Scalar diag = m(j, j);
      for (int t = 0; t < j; ++t) diag -= m(j, t) * m(j, t);
      if (!(diag > Scalar(0)) || !std::isfinite(diag)) return false;
      const Scalar l_jj = std::sqrt(diag);
      m(j, j) = l_jj;
      for (int i = j + 1; i < NU; ++i) {
        Scalar sum = m(i, j);
        for (int t = 0; t < j; ++t) sum -= m(i, t) * m(j, t);
        m(i, j) = sum / l_jj;
      }
    }
    return true;
  }

  /// inverse = (L L')^-1, column by column: L y = e_c, then L' x = y.
  static void invertFromCholesky(const MatU& l, MatU& inverse) {
    for (int c = 0; c < NU; ++c) {
      Scalar y[std::size_t{NU}] = {};
      for (int i = 0; i < NU; ++i) {
        Scalar sum = (i == c) ? Scalar(1) : Scalar(0);
        for (int t = 0; t < i; ++t) sum -= l(i, t) * y[t];
        y[i] = sum / l(i, i);
      }
      for (int i = NU - 1; i >= 0; --i) {
        Scalar sum = y[i];
        for (int t = i + 1; t < NU; ++t) sum -= l(t, i) * inverse(t, c);
        inverse(i, c) = sum / l(i, i);
      }
    }
  }

  void storePacked(int k, const MatX& p) {
    int idx = 0;
    for (int i = 0; i < NX; ++i) {
      for (int j = 0; j <= i; ++j) packed_[k][idx++] = p(i, j);
    }
  }

  /// w += P_{k+1} v. The affine terms of a flight model are mostly zero (gravity and the
  /// disturbance estimate act on the three velocities only), so a sparse v is multiplied column
  /// by column: 3 of 12 columns is a quarter of the work of the full packed product.
  template <typename Derived>
  void addAffineTerm(int k, const Eigen::MatrixBase<Derived>& v, VecX& w) const {
    int nonzero[std::size_t{NX}];
    int count = 0;
    for (int j = 0; j < NX; ++j) {
      if (v(j) != Scalar(0)) nonzero[count++] = j;
    }
    if (3 * count > NX) {
      addPackedTimes(k, v, w);
      return;
    }
    const Scalar* p = packed_[k];
    for (int n = 0; n < count; ++n) {
      const int j = nonzero[n];
      const Scalar vj = v(j);
      const Scalar* row_j = p + j * (j + 1) / 2;  // P(j, 0..j)
      for (int i = 0; i <= j; ++i) w(i) += row_j[i] * vj;
      for (int i = j + 1; i < NX; ++i) w(i) += p[i * (i + 1) / 2 + j] * vj;  // P(i, j), i > j
    }
  }

  /// w += P_{k+1} v using the packed lower triangle.
  template <typename Derived>
  void addPackedTimes(int k, const Eigen::MatrixBase<Derived>& v, VecX& w) const {
    const Scalar* p = packed_[k];
    int idx = 0;
    for (int i = 0; i < NX; ++i) {
      for (int j = 0; j < i; ++j) {
        const Scalar pij = p[idx++];
        w(i) += pij * v(j);
        w(j) += pij * v(i);
      }
      w(i) += p[idx++] * v(i);
    }
  }

  MatX a_;
  FixedSparse<Scalar, NX> a_sparse_;
  bool use_sparse_a_ = false;
  RowCompactMatrix<Scalar, NX, NU> b_rows_;  // B without its zero rows
  FixedSparse<Scalar, NX> q_sparse_;
  bool q_fits_ = false;
  // By rows: u = K x is then NU independent dot products (short addition trees) instead of a
  // chain of NX column updates, and K'g a sum of NU columns.
  GainMatrix gain_[std::size_t{N}];
  MatU re_inverse_[std::size_t{N}];
  Scalar packed_[std::size_t{N}][std::size_t{kPacked}];
};

}  // namespace airtube::solver
