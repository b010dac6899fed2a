// The dense reference solution of an OCP QP (the interior point of dense_qp_reference.cpp on
// the condensed problem), apart from the KKT checker so that a test that needs only the checker
// does not compile the reference.
#include <cmath>

#include "dense_ocp.hpp"
#include "dense_qp_reference.hpp"

namespace airtube::testing {

Eigen::VectorXd referenceSolution(const DenseOcp& qp, bool* converged) {
  // converged: the interior point converged and its crossover found the exact solution.
  const Condensed c = condense(qp);
  const auto rows = denseRows(qp);
  const Eigen::Index nu = c.hessian.rows();
  int nsoft = 0;
  for (const auto& r : rows) nsoft += std::isfinite(r.weight) ? 1 : 0;
  const Eigen::Index n = nu + nsoft;
  std::vector<Eigen::VectorXd> g_rows;
  std::vector<double> h_vals;
  int soft_index = 0;
  for (const auto& r : rows) {
    Eigen::VectorXd grad = Eigen::VectorXd::Zero(n);
    double offset = 0;
    if (r.input) {
      grad(r.var) = 1;
    } else {
      grad.head(nu) = stateRowGradient(c, r);
      offset = stateRowOffset(c, r);
    }
    const bool soft = std::isfinite(r.weight);
    if (std::isfinite(r.hi)) {
      Eigen::VectorXd gr = grad;
      if (soft) gr(nu + soft_index) = -1;
      g_rows.push_back(gr);
      h_vals.push_back(r.hi - offset);
    }
    if (std::isfinite(r.lo)) {
      Eigen::VectorXd gr = -grad;
      if (soft) gr(nu + soft_index) = -1;
      g_rows.push_back(gr);
      h_vals.push_back(offset - r.lo);
    }
    if (soft) {
      Eigen::VectorXd gr = Eigen::VectorXd::Zero(n);
      gr(nu + soft_index) = -1;
      g_rows.push_back(gr);
      h_vals.push_back(0);
      ++soft_index;
    }
  }
  Eigen::MatrixXd g(static_cast<Eigen::Index>(g_rows.size()), n);
  Eigen::VectorXd h(static_cast<Eigen::Index>(h_vals.size()));
  for (std::size_t i = 0; i < g_rows.size(); ++i) {
    g.row(static_cast<Eigen::Index>(i)) = g_rows[i].transpose();
    h(static_cast<Eigen::Index>(i)) = h_vals[i];
  }
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
  hess.topLeftCorner(nu, nu) = c.hessian;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  f.head(nu) = c.gradient;
  soft_index = 0;
  for (const auto& r : rows) {
    if (!std::isfinite(r.weight)) continue;
    hess(nu + soft_index, nu + soft_index) = r.weight2;  // the optional L2 part
    f(nu + soft_index++) = r.weight;
  }
  const DenseQpResult res = solveDenseQp(hess, f, g, h);
  if (converged) *converged = res.converged && res.polished;
  return res.w.head(nu);
}

}  // namespace airtube::testing
