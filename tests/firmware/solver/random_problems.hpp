#pragma once
/// @file
/// Seeded random OCP QPs that are feasible by construction: bounds are drawn around a random
/// trajectory that satisfies them, and the cost pulls away from it so that many bounds are active.

#include <Eigen/Eigenvalues>
#include <random>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/solver/ocp_qp.hpp"

namespace airtube::testing {

struct RandomProblemOptions {
  bool soft_states = false;        ///< state bounds soft instead of hard, with ...
  double soft_weight = 1e3;        ///< ... this L1 weight per unit ...
  double soft_quadratic = 0.0;     ///< ... and this L2 weight per unit squared
  double infinite_share = 0.2;     ///< share of bounds left infinite
  double equality_share = 0.0;     ///< share of input bounds with lower == upper
  double zero_weight_share = 0.3;  ///< share of states with no weight in Q
  double pull = 3.0;               ///< size of the linear costs that pull off the feasible point
};

template <typename Scalar, int NX, int NU, int N, int NXB>
solver::OcpQp<Scalar, NX, NU, N, NXB> randomProblem(unsigned seed,
                                                    const RandomProblemOptions& opt = {}) {
  using Qp = solver::OcpQp<Scalar, NX, NU, N, NXB>;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto randMat = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = uni(rng);
    return m;
  };
  Qp qp = Qp::unconstrained();
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(NX, NX) + 0.15 * randMat(NX, NX);
  // Keep the spectral radius at most 1 so that long horizons stay well conditioned.
  const double radius = Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().cwiseAbs().maxCoeff();
  if (radius > 1.0) a /= radius;
  const Eigen::MatrixXd b = randMat(NX, NU);
  Eigen::VectorXd qdiag(NX);
  for (int i = 0; i < NX; ++i) qdiag(i) = unit(rng) < opt.zero_weight_share ? 0.0 : 0.1 + unit(rng);
  const Eigen::MatrixXd qw = qdiag.asDiagonal();
  const Eigen::MatrixXd mr = randMat(NU, NU);
  const Eigen::MatrixXd rw = 0.1 * mr * mr.transpose() + 0.1 * Eigen::MatrixXd::Identity(NU, NU);
  qp.a = a.template cast<Scalar>();
  qp.b = b.template cast<Scalar>();
  qp.q_weight = qw.template cast<Scalar>();
  qp.r_weight = rw.template cast<Scalar>();
  qp.p_terminal = (qw + Eigen::MatrixXd::Identity(NX, NX)).template cast<Scalar>();
  Eigen::VectorXd x = randMat(NX, 1);
  qp.x0 = x.template cast<Scalar>();
  // Distinct indices (a duplicated row is its own test).
  for (int j = 0; j < NXB; ++j) qp.state_bound_index[j] = j;
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd ck = 0.05 * randMat(NX, 1);
    const Eigen::VectorXd uk = randMat(NU, 1);
    qp.c.col(k) = ck.template cast<Scalar>();
    qp.r_linear.col(k) = (opt.pull * randMat(NU, 1)).template cast<Scalar>();
    for (int i = 0; i < NU; ++i) {
      double lo = uk(i) - 0.5 * unit(rng), hi = uk(i) + 0.5 * unit(rng);
      if (unit(rng) < opt.equality_share) lo = hi = uk(i);
      qp.u_lower(i, k) = unit(rng) < opt.infinite_share ? -inf : Scalar(lo);
      qp.u_upper(i, k) = unit(rng) < opt.infinite_share ? inf : Scalar(hi);
    }
    x = a * x + b * uk + ck;
    qp.q_linear.col(k + 1) = (opt.pull * randMat(NX, 1)).template cast<Scalar>();
    for (int j = 0; j < NXB; ++j) {
      const double v = x(qp.state_bound_index[j]);
      qp.x_lower(j, k) = unit(rng) < opt.infinite_share ? -inf : Scalar(v - 0.3 * unit(rng));
      qp.x_upper(j, k) = unit(rng) < opt.infinite_share ? inf : Scalar(v + 0.3 * unit(rng));
      qp.x_soft_weight(j, k) = opt.soft_states ? Scalar(opt.soft_weight) : inf;
    }
  }
  for (int j = 0; j < NXB; ++j) qp.x_soft_quadratic[j] = Scalar(opt.soft_quadratic);
  return qp;
}

/// Relative max-norm distance of two stacked input sequences.
template <typename U1, typename U2>
double relativeDistance(const U1& u, const U2& ref) {
  return (u.template cast<double>() - ref).cwiseAbs().maxCoeff() /
         (1.0 + ref.cwiseAbs().maxCoeff());
}

}  // namespace airtube::testing
