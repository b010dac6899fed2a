#pragma once
/// @file
/// Test-side views of an OcpQp as a dense condensed QP (heap allowed): the reference solution
/// through the interior-point method, and an independent KKT checker for a returned solution.
/// The templates only copy an OcpQp into DenseOcp; the work is in dense_ocp.cpp, compiled once.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "airtube/firmware/solver/ocp_qp.hpp"

namespace airtube::testing {

/// An OcpQp in dynamic-size double matrices (same layout and meaning).
struct DenseOcp {
  int nx = 0, nu = 0, horizon = 0, nxb = 0;
  Eigen::MatrixXd a, b, q_weight, r_weight, s_cross, p_terminal;
  Eigen::MatrixXd c, q_linear, r_linear, u_lower, u_upper, x_lower, x_upper, x_soft_weight;
  Eigen::VectorXd x0;
  std::vector<int> state_bound_index;
  /// Directional rows (ocp_qp.hpp): further components of row j (-1 none) and the coefficients,
  /// column (k - 1) nxb + j.
  std::vector<std::vector<int>> state_row_extra_index;
  Eigen::MatrixXd x_row_coeff;
  std::vector<double> x_soft_quadratic;  ///< L2 weight per bounded component
};

template <typename Qp>
DenseOcp toDense(const Qp& qp) {
  DenseOcp d;
  d.nx = Qp::kNx;
  d.nu = Qp::kNu;
  d.horizon = Qp::kHorizon;
  d.nxb = Qp::kNumStateBounds;
  d.a = qp.a.template cast<double>();
  d.b = qp.b.template cast<double>();
  d.q_weight = qp.q_weight.template cast<double>();
  d.r_weight = qp.r_weight.template cast<double>();
  d.s_cross = qp.s_cross.template cast<double>();
  d.p_terminal = qp.p_terminal.template cast<double>();
  d.c = qp.c.template cast<double>();
  d.q_linear = qp.q_linear.template cast<double>();
  d.r_linear = qp.r_linear.template cast<double>();
  d.u_lower = qp.u_lower.template cast<double>();
  d.u_upper = qp.u_upper.template cast<double>();
  d.x_lower = qp.x_lower.template cast<double>();
  d.x_upper = qp.x_upper.template cast<double>();
  d.x_soft_weight = qp.x_soft_weight.template cast<double>();
  d.x0 = qp.x0.template cast<double>();
  d.state_bound_index.assign(qp.state_bound_index, qp.state_bound_index + Qp::kNumStateBounds);
  for (int j = 0; j < Qp::kNumStateBounds; ++j) {
    d.state_row_extra_index.emplace_back(qp.state_row_extra_index[j],
                                         qp.state_row_extra_index[j] + (solver::kMaxRowTerms - 1));
  }
  d.x_row_coeff = qp.x_row_coeff.template cast<double>();
  for (int j = 0; j < Qp::kNumStateBounds; ++j) {
    d.x_soft_quadratic.push_back(double(qp.x_soft_quadratic[j]));
  }
  return d;
}

/// x = free + gamma u (all stages stacked, x_0..x_N), with u stacked u_0..u_{N-1}.
struct Condensed {
  Eigen::MatrixXd gamma;    ///< (N+1) NX x N NU
  Eigen::VectorXd free;     ///< states with u = 0
  Eigen::MatrixXd hessian;  ///< of the cost in u
  Eigen::VectorXd gradient;
};

/// One bound row as the solver numbers them.
struct DenseRow {
  int row;
  bool input;
  int var;  ///< index into stacked u (input rows)
  double lo, hi, weight;
  double weight2;  ///< L2 weight of the violation (soft rows), 0 = none
  /// State rows: (index into stacked x, coefficient) of each component the row combines.
  std::vector<std::pair<int, double>> terms;
};

Condensed condense(const DenseOcp& qp);
std::vector<DenseRow> denseRows(const DenseOcp& qp);
/// A row's value for stacked inputs u and the stacked states x they give.
double rowValue(const DenseRow& r, const Eigen::VectorXd& u, const Eigen::VectorXd& x);
/// A state row's value as offset + gradient' u (x = free + gamma u): its gradient in u ...
Eigen::VectorXd stateRowGradient(const Condensed& c, const DenseRow& r);
/// ... and its value at u = 0.
double stateRowOffset(const Condensed& c, const DenseRow& r);

/// The reference solution: u stacked, through the interior-point method with one slack per
/// soft row (x - hi <= s, lo - x <= s, s >= 0, cost weight * s + weight2 / 2 * s^2). `converged`:
/// the interior point converged and its crossover found the exact solution.
Eigen::VectorXd referenceSolution(const DenseOcp& qp, bool* converged = nullptr);

template <typename Qp>
Eigen::VectorXd referenceSolution(const Qp& qp, bool* converged = nullptr) {
  return referenceSolution(toDense(qp), converged);
}

/// Result of the independent KKT check (relative residuals).
struct KktCheck {
  double stationarity = 0;
  double primal = 0;
  double dual = 0;
  double complementarity = 0;
  double dynamics = 0;
  double worst() const { return std::max({stationarity, primal, dual, complementarity, dynamics}); }
};

/// Checks a returned solution (x: NX x N+1, u: NU x N, one multiplier per row) on the condensed
/// problem: H u + f + sum_rows lambda_row d(row)/du = 0, bounds, multiplier signs and boxes,
/// complementarity; the states must follow the dynamics.
KktCheck checkKkt(const DenseOcp& qp, const Eigen::MatrixXd& x, const Eigen::MatrixXd& u,
                  const Eigen::VectorXd& multipliers);

template <typename Qp, typename Traj, typename MultiplierFn>
KktCheck checkKkt(const Qp& qp, const Traj& t, MultiplierFn multiplier) {
  constexpr int kRows = Qp::kHorizon * (Qp::kNu + Qp::kNumStateBounds);
  Eigen::VectorXd lambda(kRows);
  for (int row = 0; row < kRows; ++row) lambda(row) = double(multiplier(row));
  return checkKkt(toDense(qp), t.x.template cast<double>(), t.u.template cast<double>(), lambda);
}

}  // namespace airtube::testing
