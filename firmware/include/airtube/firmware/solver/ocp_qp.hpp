#pragma once
/// @file
/// The optimal-control QP solved every control period, with all sizes fixed at compile time.
///
///   min  sum_{k=0}^{N-1} [ 1/2 x_k'Q x_k + 1/2 u_k'R u_k + u_k'S x_k + q_k'x_k + r_k'u_k ]
///        + 1/2 x_N'P x_N + q_N'x_N  + sum_soft [rho |violation| + 1/2 rho2 violation^2]
///   s.t. x_{k+1} = A x_k + B u_k + c_k,   x_0 given,
///        u_lo(k) <= u_k <= u_hi(k)                       (hard, k = 0..N-1)
///        x_lo(k) <= g_jk' x_k <= x_hi(k), j < NXB          (hard or L1-soft, k = 1..N)
///
/// A state row is one component, g_jk' x_k = x_k[idx_j] (the usual case), or a *directional*
/// row: up to kMaxRowTerms components with coefficients that may change from stage to stage,
/// g_jk' x_k = sum_t coeff_t(j, k) x_k[idx_t(j)]. A tube in the path's own frame is such a row:
/// the displacement along the path's normal n_k is n_k' p_k, three position components.
///
/// Q, P positive semidefinite, R positive definite. Infinite bounds are allowed (the row is
/// then never active); lower == upper is an equality. A soft state bound with weight rho costs
/// rho per unit of violation: an exact penalty, so the solution equals the hard one whenever
/// that one exists and rho exceeds its multiplier. The optional quadratic part rho2 (per state
/// component, 0 = none) makes a violation cost more the larger it is; the L1 part keeps the
/// penalty exact.

#include <Eigen/Core>
#include <cstddef>
#include <limits>

namespace airtube::solver {

/// Components a directional state row may combine (three: a direction in position space).
inline constexpr int kMaxRowTerms = 3;

template <typename Scalar, int NX, int NU, int N, int NXB>
struct OcpQp {
  static_assert(NX > 0 && NU > 0 && N > 0 && NXB > 0, "bad OCP sizes");
  static constexpr int kNx = NX;
  static constexpr int kNu = NU;
  static constexpr int kHorizon = N;
  static constexpr int kNumStateBounds = NXB;

  Eigen::Matrix<Scalar, NX, NX> a;
  Eigen::Matrix<Scalar, NX, NU> b;
  Eigen::Matrix<Scalar, NX, NX> q_weight;     ///< Q, stages 1..N-1 (stage 0 is constant)
  Eigen::Matrix<Scalar, NU, NU> r_weight;     ///< R
  Eigen::Matrix<Scalar, NU, NX> s_cross;      ///< S (u'S x), usually zero
  Eigen::Matrix<Scalar, NX, NX> p_terminal;   ///< P
  Eigen::Matrix<Scalar, NX, N> c;             ///< column k: affine term of step k
  Eigen::Matrix<Scalar, NX, N + 1> q_linear;  ///< column k: q_k, column N: terminal
  Eigen::Matrix<Scalar, NU, N> r_linear;      ///< column k: r_k
  Eigen::Matrix<Scalar, NX, 1> x0;
  Eigen::Matrix<Scalar, NU, N> u_lower;  ///< column k: bounds of u_k
  Eigen::Matrix<Scalar, NU, N> u_upper;
  Eigen::Matrix<Scalar, NXB, N> x_lower;  ///< column k-1: bounds of x_k, k = 1..N
  Eigen::Matrix<Scalar, NXB, N> x_upper;
  Eigen::Matrix<Scalar, NXB, N> x_soft_weight;  ///< L1 weight per unit; +inf = hard bound
  /// L2 weight per unit squared of each bounded component's violation (soft rows only), >= 0.
  Scalar x_soft_quadratic[std::size_t{NXB}];
  int state_bound_index[std::size_t{NXB}];  ///< which state component row j bounds (its first term)
  /// Further components of a directional row j (-1: none; a row whose first entry is -1 is a
  /// plain row, x_k[state_bound_index[j]]).
  int state_row_extra_index[std::size_t{NXB}][std::size_t{kMaxRowTerms - 1}];
  /// Coefficients of the directional rows: column (k - 1) NXB + j holds row j's at stage k, in
  /// the order state_bound_index[j], state_row_extra_index[j][0], ... (unused terms ignored).
  /// Not read for plain rows. (NXB N kMaxRowTerms numbers: 4.2 KB in double at flight sizes.)
  Eigen::Matrix<Scalar, kMaxRowTerms, NXB * N> x_row_coeff;

  /// True when row j combines more than one component.
  [[nodiscard]] bool isDirectionalRow(int j) const { return state_row_extra_index[j][0] >= 0; }

  /// A problem with zero data, identity weights, no bounds (all infinite), hard state rows on
  /// the first NXB state components.
  static OcpQp unconstrained() {
    OcpQp qp;
    qp.setUnconstrained();
    return qp;
  }

  /// The same, in place: a flight computer's set-up uses this, since at flight sizes a problem
  /// is about 23 KB in double, too much for a temporary on a microcontroller's stack.
  void setUnconstrained() {
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    a.setIdentity();
    b.setZero();
    q_weight.setIdentity();
    r_weight.setIdentity();
    s_cross.setZero();
    p_terminal.setIdentity();
    c.setZero();
    q_linear.setZero();
    r_linear.setZero();
    x0.setZero();
    u_lower.setConstant(-inf);
    u_upper.setConstant(inf);
    x_lower.setConstant(-inf);
    x_upper.setConstant(inf);
    x_soft_weight.setConstant(inf);
    for (int j = 0; j < NXB; ++j) {
      state_bound_index[j] = j;
      x_soft_quadratic[j] = Scalar(0);
      for (int t = 0; t + 1 < kMaxRowTerms; ++t) state_row_extra_index[j][t] = -1;
    }
    x_row_coeff.setZero();
    x_row_coeff.row(0).setOnes();
  }
};

/// A state-input trajectory: x_0..x_N and u_0..u_{N-1}.
template <typename Scalar, int NX, int NU, int N>
struct Trajectory {
  Eigen::Matrix<Scalar, NX, N + 1> x;
  Eigen::Matrix<Scalar, NU, N> u;
};

}  // namespace airtube::solver
