#include "dense_ocp.hpp"

#include <cmath>

namespace airtube::testing {

Condensed condense(const DenseOcp& qp) {
  const int NX = qp.nx, NU = qp.nu, N = qp.horizon;
  Condensed c;
  c.gamma = Eigen::MatrixXd::Zero((N + 1) * NX, N * NU);
  c.free = Eigen::VectorXd::Zero((N + 1) * NX);
  const Eigen::MatrixXd a = qp.a;
  const Eigen::MatrixXd b = qp.b;
  c.free.head(NX) = qp.x0;
  for (int k = 0; k < N; ++k) {
    c.free.segment((k + 1) * NX, NX) = a * c.free.segment(k * NX, NX) + qp.c.col(k);
    c.gamma.block((k + 1) * NX, 0, NX, N * NU) = a * c.gamma.block(k * NX, 0, NX, N * NU);
    c.gamma.block((k + 1) * NX, k * NU, NX, NU) += b;
  }
  // Cost: sum_k 1/2 x'Qx + 1/2 u'Ru + u'Sx + q'x + r'u, terminal P, q_N.
  const Eigen::Index nx_all = (N + 1) * NX, nu_all = N * NU;
  Eigen::MatrixXd qbig = Eigen::MatrixXd::Zero(nx_all, nx_all);
  Eigen::MatrixXd rbig = Eigen::MatrixXd::Zero(nu_all, nu_all);
  Eigen::MatrixXd sbig = Eigen::MatrixXd::Zero(nu_all, nx_all);
  Eigen::VectorXd qlin(nx_all), rlin(nu_all);
  for (int k = 0; k <= N; ++k) {
    qlin.segment(k * NX, NX) = qp.q_linear.col(k);
    if (k > 0 && k < N) qbig.block(k * NX, k * NX, NX, NX) = qp.q_weight;
    if (k == N) qbig.block(k * NX, k * NX, NX, NX) = qp.p_terminal;
    if (k < N) {
      rbig.block(k * NU, k * NU, NU, NU) = qp.r_weight;
      sbig.block(k * NU, k * NX, NU, NX) = qp.s_cross;
      rlin.segment(k * NU, NU) = qp.r_linear.col(k);
    }
  }
  qlin.head(NX).setZero();  // stage-0 state is fixed
  const Eigen::MatrixXd& g = c.gamma;
  c.hessian = g.transpose() * qbig * g + rbig + sbig * g + g.transpose() * sbig.transpose();
  c.hessian = 0.5 * (c.hessian + c.hessian.transpose()).eval();
  c.gradient = g.transpose() * (qbig * c.free + qlin) + rlin + sbig * c.free;
  return c;
}

std::vector<DenseRow> denseRows(const DenseOcp& qp) {
  const int NX = qp.nx, NU = qp.nu, N = qp.horizon, NXB = qp.nxb;
  std::vector<DenseRow> rows;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < NU; ++i) {
      rows.push_back({k * NU + i,
                      true,
                      k * NU + i,
                      double(qp.u_lower(i, k)),
                      double(qp.u_upper(i, k)),
                      INFINITY,
                      0.0,
                      {}});
    }
  }
  for (int k = 1; k <= N; ++k) {
    for (int j = 0; j < NXB; ++j) {
      DenseRow r{N * NU + (k - 1) * NXB + j,
                 false,
                 -1,
                 double(qp.x_lower(j, k - 1)),
                 double(qp.x_upper(j, k - 1)),
                 double(qp.x_soft_weight(j, k - 1)),
                 std::isfinite(qp.x_soft_weight(j, k - 1)) ? qp.x_soft_quadratic[j] : 0.0,
                 {}};
      const int col = (k - 1) * NXB + j;
      const bool directional = qp.state_row_extra_index[j][0] >= 0;
      r.terms.push_back(
          {k * NX + qp.state_bound_index[j], directional ? qp.x_row_coeff(0, col) : 1.0});
      for (std::size_t t = 0; directional && t < qp.state_row_extra_index[j].size(); ++t) {
        const int i = qp.state_row_extra_index[j][t];
        if (i >= 0) r.terms.push_back({k * NX + i, qp.x_row_coeff(static_cast<int>(t) + 1, col)});
      }
      rows.push_back(r);
    }
  }
  return rows;
}

double rowValue(const DenseRow& r, const Eigen::VectorXd& u, const Eigen::VectorXd& x) {
  if (r.input) return u(r.var);
  double v = 0;
  for (const auto& [index, coeff] : r.terms) v += coeff * x(index);
  return v;
}

Eigen::VectorXd stateRowGradient(const Condensed& c, const DenseRow& r) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(c.gamma.cols());
  for (const auto& [index, coeff] : r.terms) g += coeff * c.gamma.row(index).transpose();
  return g;
}

double stateRowOffset(const Condensed& c, const DenseRow& r) {
  double v = 0;
  for (const auto& [index, coeff] : r.terms) v += coeff * c.free(index);
  return v;
}

KktCheck checkKkt(const DenseOcp& qp, const Eigen::MatrixXd& xs, const Eigen::MatrixXd& us,
                  const Eigen::VectorXd& multipliers) {
  const int NX = qp.nx, NU = qp.nu, N = qp.horizon;
  const Condensed c = condense(qp);
  const auto rows = denseRows(qp);
  Eigen::VectorXd u(N * NU), x((N + 1) * NX);
  for (int k = 0; k < N; ++k) u.segment(k * NU, NU) = us.col(k);
  for (int k = 0; k <= N; ++k) x.segment(k * NX, NX) = xs.col(k);
  KktCheck out;
  const Eigen::VectorXd x_dyn = c.free + c.gamma * u;
  out.dynamics = (x - x_dyn).cwiseAbs().maxCoeff() / (1.0 + x_dyn.cwiseAbs().maxCoeff());

  Eigen::VectorXd grad = c.hessian * u + c.gradient;
  double scale =
      1.0 + std::max((c.hessian * u).cwiseAbs().maxCoeff(), c.gradient.cwiseAbs().maxCoeff());
  for (const auto& r : rows) {
    const double lam = multipliers(r.row);
    const double v = rowValue(r, u, x_dyn);
    const double bscale = 1.0 + std::max(std::isfinite(r.lo) ? std::abs(r.lo) : 0.0,
                                         std::isfinite(r.hi) ? std::abs(r.hi) : 0.0);
    if (lam != 0) {
      Eigen::VectorXd d = Eigen::VectorXd::Zero(N * NU);
      if (r.input) {
        d(r.var) = 1;
      } else {
        d = stateRowGradient(c, r);
      }
      grad += lam * d;
      scale = std::max(scale, 1.0 + std::abs(lam) * d.cwiseAbs().maxCoeff());
    }
    const double above = v - r.hi, below = r.lo - v;
    const bool soft = std::isfinite(r.weight);
    if (!soft) out.primal = std::max(out.primal, std::max(above, below) / bscale);
    // Dual: lambda > 0 needs a finite upper bound, < 0 a finite lower, |lambda| <= weight.
    if (lam > 0 && !std::isfinite(r.hi)) out.dual = std::max(out.dual, 1.0);
    if (lam < 0 && !std::isfinite(r.lo)) out.dual = std::max(out.dual, 1.0);
    const double past = lam > 0 ? above : below;
    if (soft && lam != 0 && past > 0) {
      // Past a soft bound: the multiplier must be the penalty's slope there (weight + weight2 x
      // violation; weight2 may be 0), or, if the row is only past it by rounding, be a
      // multiplier of the bound held. The residual is the smaller of the two readings. The
      // held reading is the violation itself, not scaled by the multiplier: a bound violated by
      // metres with a tiny multiplier is no optimum.
      const double slope = r.weight + r.weight2 * past;
      const double as_stretched = std::abs(std::abs(lam) - slope) / (1.0 + slope);
      const double as_held = std::max((std::abs(lam) - r.weight) / (1.0 + r.weight), past / bscale);
      out.complementarity = std::max(out.complementarity, std::min(as_stretched, as_held));
      continue;
    }
    if (soft) out.dual = std::max(out.dual, (std::abs(lam) - r.weight) / (1.0 + r.weight));
    // Complementarity, with the soft cases: |lambda| < weight needs the bound held exactly,
    // |lambda| = weight needs the bound reached or violated; lambda = 0 needs no violation
    // beyond the bound for soft rows (else the penalty would push back).
    const double lscale = 1.0 + std::abs(lam);
    if (lam > 0) {
      const bool at_weight = soft && lam >= r.weight * (1 - 1e-12);
      const double gap = at_weight ? std::max(0.0, -above) : std::abs(above);
      out.complementarity = std::max(out.complementarity, lam * gap / (lscale * bscale));
    } else if (lam < 0) {
      const bool at_weight = soft && -lam >= r.weight * (1 - 1e-12);
      const double gap = at_weight ? std::max(0.0, -below) : std::abs(below);
      out.complementarity = std::max(out.complementarity, -lam * gap / (lscale * bscale));
    } else if (soft) {
      out.primal = std::max(out.primal, std::max(above, below) / bscale);
    }
  }
  out.stationarity = grad.cwiseAbs().maxCoeff() / scale;
  out.primal = std::max(out.primal, 0.0);
  out.dual = std::max(out.dual, 0.0);
  return out;
}

}  // namespace airtube::testing
