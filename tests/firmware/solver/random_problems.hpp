#pragma once
/// @file
/// Seeded random OCP QPs that are feasible by construction: bounds are drawn around a random
/// trajectory that satisfies them, and the cost pulls away from it so that many bounds are active.
/// The drawing is done once in dynamic-size double matrices (random_problems.cpp); the template
/// below only copies the result into a fixed-size OcpQp, so that each size costs little to compile.

#include <limits>

#include "airtube/firmware/solver/ocp_qp.hpp"
#include "dense_ocp.hpp"

namespace airtube::testing {

struct RandomProblemOptions {
  bool soft_states = false;        ///< state bounds soft instead of hard, with ...
  double soft_weight = 1e3;        ///< ... this L1 weight per unit ...
  double soft_quadratic = 0.0;     ///< ... and this L2 weight per unit squared
  double infinite_share = 0.2;     ///< share of bounds left infinite
  double equality_share = 0.0;     ///< share of input bounds with lower == upper
  double zero_weight_share = 0.3;  ///< share of states with no weight in Q
  double pull = 3.0;               ///< size of the linear costs that pull off the feasible point
  /// Every state row directional (ocp_qp.hpp): row j combines states j, j+1, j+2 (mod NX, as
  /// many as NX allows, up to three) with coefficients drawn afresh at every stage.
  bool directional_rows = false;
};

/// The random problem of `seed` at the given sizes, in double (S = 0, state bound j on state j,
/// or from state j on with directional rows).
DenseOcp randomDenseProblem(int nx, int nu, int horizon, int nxb, unsigned seed,
                            const RandomProblemOptions& opt);

template <typename Scalar, int NX, int NU, int N, int NXB>
solver::OcpQp<Scalar, NX, NU, N, NXB> randomProblem(unsigned seed,
                                                    const RandomProblemOptions& opt = {}) {
  using Qp = solver::OcpQp<Scalar, NX, NU, N, NXB>;
  const DenseOcp d = randomDenseProblem(NX, NU, N, NXB, seed, opt);
  Qp qp = Qp::unconstrained();
  qp.a = d.a.cast<Scalar>();
  qp.b = d.b.cast<Scalar>();
  qp.q_weight = d.q_weight.cast<Scalar>();
  qp.r_weight = d.r_weight.cast<Scalar>();
  qp.p_terminal = d.p_terminal.cast<Scalar>();
  qp.x0 = d.x0.cast<Scalar>();
  qp.c = d.c.cast<Scalar>();
  qp.q_linear = d.q_linear.cast<Scalar>();
  qp.r_linear = d.r_linear.cast<Scalar>();
  qp.u_lower = d.u_lower.cast<Scalar>();
  qp.u_upper = d.u_upper.cast<Scalar>();
  qp.x_lower = d.x_lower.cast<Scalar>();
  qp.x_upper = d.x_upper.cast<Scalar>();
  qp.x_soft_weight = d.x_soft_weight.cast<Scalar>();
  for (int j = 0; j < NXB; ++j) {
    qp.state_bound_index[j] = d.state_bound_index[j];
    qp.x_soft_quadratic[j] = Scalar(d.x_soft_quadratic[j]);
    for (int t = 0; t + 1 < solver::kMaxRowTerms; ++t) {
      qp.state_row_extra_index[j][t] = d.state_row_extra_index[j][t];
    }
  }
  qp.x_row_coeff = d.x_row_coeff.cast<Scalar>();
  return qp;
}

/// Relative max-norm distance of two stacked input sequences.
template <typename U1, typename U2>
double relativeDistance(const U1& u, const U2& ref) {
  return (u.template cast<double>() - ref).cwiseAbs().maxCoeff() /
         (1.0 + ref.cwiseAbs().maxCoeff());
}

}  // namespace airtube::testing
