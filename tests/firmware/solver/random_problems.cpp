// The random problem generator of random_problems.hpp, in dynamic sizes so that it is compiled
// once. The draws happen in a fixed order: a seed gives the same problem at every precision.
#include "random_problems.hpp"

#include <cmath>
#include <random>

namespace airtube::testing {

DenseOcp randomDenseProblem(int nx, int nu, int horizon, int nxb, unsigned seed,
                            const RandomProblemOptions& opt) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto randMat = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = uni(rng);
    return m;
  };
  const double inf = std::numeric_limits<double>::infinity();
  DenseOcp d;
  d.nx = nx;
  d.nu = nu;
  d.horizon = horizon;
  d.nxb = nxb;
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(nx, nx) + 0.15 * randMat(nx, nx);
  // Keep the spectral radius at most 1 so that long horizons stay well conditioned. The bound
  // ||A^64||_F^(1/64) is never below the radius (rho(A)^k = rho(A^k) <= ||A^k||) and a few per
  // cent above it here; six squarings, each normalised so that nothing overflows. (An
  // EigenSolver gave the radius itself, but it was the slowest template code of the test
  // support to compile: 13 s of GCC, 23 s under the sanitizers.)
  Eigen::MatrixXd power = a;
  double log_scale = 0.0;  // log of the factor divided out of power so far
  for (int squaring = 0; squaring < 6; ++squaring) {
    const Eigen::MatrixXd next = power * power;
    power = next;
    log_scale *= 2.0;
    const double norm = power.norm();
    if (!(norm > 0.0)) break;  // nilpotent: the radius is 0
    power /= norm;
    log_scale += std::log(norm);
  }
  const double radius_bound = std::exp(log_scale / 64.0);
  if (radius_bound > 1.0) a /= radius_bound;
  d.a = a;
  d.b = randMat(nx, nu);
  Eigen::VectorXd qdiag(nx);
  for (int i = 0; i < nx; ++i) qdiag(i) = unit(rng) < opt.zero_weight_share ? 0.0 : 0.1 + unit(rng);
  d.q_weight = qdiag.asDiagonal();
  const Eigen::MatrixXd mr = randMat(nu, nu);
  d.r_weight = 0.1 * mr * mr.transpose() + 0.1 * Eigen::MatrixXd::Identity(nu, nu);
  d.s_cross = Eigen::MatrixXd::Zero(nx, nu);
  d.p_terminal = d.q_weight + Eigen::MatrixXd::Identity(nx, nx);
  Eigen::VectorXd x = randMat(nx, 1);
  d.x0 = x;
  // Distinct indices (a duplicated row is its own test).
  for (int j = 0; j < nxb; ++j) d.state_bound_index.push_back(j);
  d.x_row_coeff = Eigen::MatrixXd::Zero(solver::kMaxRowTerms, nxb * horizon);
  d.x_row_coeff.row(0).setOnes();
  for (int j = 0; j < nxb; ++j) {
    std::vector<int> extra(solver::kMaxRowTerms - 1, -1);
    for (int t = 0; opt.directional_rows && t + 1 < solver::kMaxRowTerms && t + 1 < nx; ++t) {
      extra[static_cast<std::size_t>(t)] = (j + t + 1) % nx;
    }
    d.state_row_extra_index.push_back(extra);
  }
  d.c.resize(nx, horizon);
  d.q_linear = Eigen::MatrixXd::Zero(nx, horizon + 1);
  d.r_linear.resize(nu, horizon);
  d.u_lower.resize(nu, horizon);
  d.u_upper.resize(nu, horizon);
  d.x_lower.resize(nxb, horizon);
  d.x_upper.resize(nxb, horizon);
  d.x_soft_weight.resize(nxb, horizon);
  for (int k = 0; k < horizon; ++k) {
    const Eigen::VectorXd ck = 0.05 * randMat(nx, 1);
    const Eigen::VectorXd uk = randMat(nu, 1);
    d.c.col(k) = ck;
    d.r_linear.col(k) = opt.pull * randMat(nu, 1);
    for (int i = 0; i < nu; ++i) {
      double lo = uk(i) - 0.5 * unit(rng), hi = uk(i) + 0.5 * unit(rng);
      if (unit(rng) < opt.equality_share) lo = hi = uk(i);
      d.u_lower(i, k) = unit(rng) < opt.infinite_share ? -inf : lo;
      d.u_upper(i, k) = unit(rng) < opt.infinite_share ? inf : hi;
    }
    x = d.a * x + d.b * uk + ck;
    d.q_linear.col(k + 1) = opt.pull * randMat(nx, 1);
    for (int j = 0; j < nxb; ++j) {
      double v = x(d.state_bound_index[j]);
      if (opt.directional_rows) {
        // A direction that keeps its first component away from zero, then the row's value.
        const int col = k * nxb + j;
        d.x_row_coeff(0, col) = 0.5 + unit(rng);
        v *= d.x_row_coeff(0, col);
        for (int t = 0; t + 1 < solver::kMaxRowTerms; ++t) {
          const int i =
              d.state_row_extra_index[static_cast<std::size_t>(j)][static_cast<std::size_t>(t)];
          if (i < 0) continue;
          d.x_row_coeff(t + 1, col) = uni(rng);
          v += d.x_row_coeff(t + 1, col) * x(i);
        }
      }
      d.x_lower(j, k) = unit(rng) < opt.infinite_share ? -inf : v - 0.3 * unit(rng);
      d.x_upper(j, k) = unit(rng) < opt.infinite_share ? inf : v + 0.3 * unit(rng);
      d.x_soft_weight(j, k) = opt.soft_states ? opt.soft_weight : inf;
    }
  }
  d.x_soft_quadratic.assign(nxb, opt.soft_quadratic);
  return d;
}

}  // namespace airtube::testing
