#include "dense_qp_reference.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace airtube::testing {
namespace {
// G by rows, its nonzeros only. The condensed problems are mostly zeros (a state row depends on
// the inputs before its stage, a slack appears in three rows), so the products with G below,
// the reduced matrix above all, skip them: the largest random case's test ran 18.4 -> 5.0 s.
struct SparseRows {
  std::vector<Eigen::Index> start;  // row i's entries: [start[i], start[i + 1])
  std::vector<Eigen::Index> column;
  std::vector<double> value;

  explicit SparseRows(const Eigen::MatrixXd& g) {
    start.reserve(static_cast<std::size_t>(g.rows()) + 1);
    for (Eigen::Index i = 0; i < g.rows(); ++i) {
      start.push_back(static_cast<Eigen::Index>(column.size()));
      for (Eigen::Index j = 0; j < g.cols(); ++j) {
        if (g(i, j) == 0.0) continue;
        column.push_back(j);
        value.push_back(g(i, j));
      }
    }
    start.push_back(static_cast<Eigen::Index>(column.size()));
  }
  Eigen::Index rows() const { return static_cast<Eigen::Index>(start.size()) - 1; }
  std::size_t begin(Eigen::Index i) const {
    return static_cast<std::size_t>(start[static_cast<std::size_t>(i)]);
  }
  std::size_t end(Eigen::Index i) const {
    return static_cast<std::size_t>(start[static_cast<std::size_t>(i) + 1]);
  }

  /// G v
  Eigen::VectorXd times(const Eigen::VectorXd& v) const {
    Eigen::VectorXd out(rows());
    for (Eigen::Index i = 0; i < rows(); ++i) {
      double sum = 0.0;
      for (std::size_t e = begin(i); e < end(i); ++e) sum += value[e] * v(column[e]);
      out(i) = sum;
    }
    return out;
  }
  /// G' v, of length n
  Eigen::VectorXd transposeTimes(const Eigen::VectorXd& v, Eigen::Index n) const {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < rows(); ++i) {
      for (std::size_t e = begin(i); e < end(i); ++e) out(column[e]) += value[e] * v(i);
    }
    return out;
  }
  /// k += G' diag(d) G, the lower half only (what LDLT reads)
  void addWeightedGramLower(const Eigen::VectorXd& d, Eigen::MatrixXd& k) const {
    for (Eigen::Index i = 0; i < rows(); ++i) {
      for (std::size_t a = begin(i); a < end(i); ++a) {
        const double da = d(i) * value[a];
        for (std::size_t b = begin(i); b < end(i); ++b) {
          if (column[b] > column[a]) break;  // columns ascend: the rest is above the diagonal
          k(column[a], column[b]) += da * value[b];
        }
      }
    }
  }
};

// Largest step in (0, 1] keeping v + a dv > 0.
double maxStep(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
  double a = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (dv(i) < 0) a = std::min(a, -v(i) / dv(i));
  }
  return a;
}
}  // namespace

DenseQpResult solveDenseQp(const Eigen::MatrixXd& h, const Eigen::VectorXd& f,
                           const Eigen::MatrixXd& g, const Eigen::VectorXd& hvec, double tol,
                           int max_iterations) {
  const Eigen::Index n = f.size(), m = hvec.size();
  DenseQpResult out;
  const SparseRows gs(g);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd s = hvec.cwiseMax(1.0);        // slack of G w + s = h (w = 0)
  Eigen::VectorXd z = Eigen::VectorXd::Ones(m);  // multipliers
  const double scale = 1.0 + std::max(f.cwiseAbs().maxCoeff(), hvec.cwiseAbs().maxCoeff());
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::VectorXd r_dual = h * w + f + gs.transposeTimes(z, n);
    const Eigen::VectorXd r_prim = gs.times(w) + s - hvec;
    const double mu = s.dot(z) / static_cast<double>(m);
    out.iterations = it;
    // The reduced system's rounding floors the dual residual near 1e-8 once mu is tiny, and
    // pushing on makes it diverge: stop there; the crossover below makes the answer exact.
    if (r_dual.cwiseAbs().maxCoeff() < 1e3 * tol * scale &&
        r_prim.cwiseAbs().maxCoeff() < tol * scale && mu < tol * scale) {
      break;
    }
    // Reduced system: (H + G' diag(z/s) G) dw = rhs.
    const Eigen::VectorXd d = z.cwiseQuotient(s);
    Eigen::MatrixXd k = h;
    gs.addWeightedGramLower(d, k);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(k);  // (reads the lower half)
    auto direction = [&](const Eigen::VectorXd& r_comp, Eigen::VectorXd& dw, Eigen::VectorXd& ds,
                         Eigen::VectorXd& dz) {
      // Newton on: H dw + G'dz = -r_dual; G dw + ds = -r_prim; Z ds + S dz = -r_comp.
      const Eigen::VectorXd rhs =
          -r_dual + gs.transposeTimes((r_comp - z.cwiseProduct(r_prim)).cwiseQuotient(s), n);
      dw = ldlt.solve(rhs);
      ds = -r_prim - gs.times(dw);
      dz = (-r_comp - z.cwiseProduct(ds)).cwiseQuotient(s);
    };
    Eigen::VectorXd dw, ds, dz;
    const Eigen::VectorXd comp = s.cwiseProduct(z);
    direction(comp, dw, ds, dz);  // affine predictor
    const double a_aff = std::min(maxStep(s, ds), maxStep(z, dz));
    const double mu_aff = (s + a_aff * ds).dot(z + a_aff * dz) / static_cast<double>(m);
    const double sigma = std::pow(mu_aff / mu, 3);
    const Eigen::VectorXd comp_corr =
        comp + ds.cwiseProduct(dz) - Eigen::VectorXd::Constant(m, sigma * mu);
    direction(comp_corr, dw, ds, dz);
    const double a = 0.99 * std::min(maxStep(s, ds), maxStep(z, dz));
    if (a < 1e-14) break;  // stalled at the limit of double precision
    w += std::min(1.0, a) * dw;
    s += std::min(1.0, a) * ds;
    z += std::min(1.0, a) * dz;
  }
  out.w = w;
  out.multipliers = z;
  // Near the solution the interior point is accurate to about sqrt(mu). Finish with a
  // crossover: hold the constraints it found active with equality and solve that KKT system
  // exactly (least squares, since degenerate sets may be dependent); keep it if it checks.
  const Eigen::VectorXd r_dual = h * w + f + g.transpose() * z;
  const double mu = s.dot(z) / static_cast<double>(m);
  out.converged = r_dual.cwiseAbs().maxCoeff() < 1e-6 * scale && mu < 1e-8 * scale;
  if (!out.converged) return out;
  std::vector<bool> in_set(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) in_set[static_cast<std::size_t>(i)] = z(i) > s(i);
  // A few rounds of corrections when the guess was off: add violated rows, drop rows with a
  // negative multiplier (the interior point has put us next to the answer already).
  for (int round = 0; round < 30; ++round) {
    std::vector<Eigen::Index> active;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (in_set[static_cast<std::size_t>(i)]) active.push_back(i);
    }
    const Eigen::Index na = static_cast<Eigen::Index>(active.size());
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + na, n + na);
    Eigen::VectorXd rhs(n + na);
    kkt.topLeftCorner(n, n) = h;
    rhs.head(n) = -f;
    for (Eigen::Index i = 0; i < na; ++i) {
      const Eigen::Index row = active[static_cast<std::size_t>(i)];
      kkt.block(n + i, 0, 1, n) = g.row(row);
      kkt.block(0, n + i, n, 1) = g.row(row).transpose();
      rhs(n + i) = hvec(row);
    }
    const Eigen::VectorXd sol = kkt.completeOrthogonalDecomposition().solve(rhs);
    const Eigen::VectorXd w_exact = sol.head(n);
    const Eigen::VectorXd viol = g * w_exact - hvec;
    const double stat = (kkt * sol - rhs).cwiseAbs().maxCoeff();
    bool changed = false;
    for (Eigen::Index i = 0; i < na; ++i) {
      if (sol(n + i) < -1e-10 * scale) {
        in_set[static_cast<std::size_t>(active[static_cast<std::size_t>(i)])] = false;
        changed = true;
      }
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      if (!in_set[static_cast<std::size_t>(i)] && viol(i) > 1e-10 * scale) {
        in_set[static_cast<std::size_t>(i)] = true;
        changed = true;
      }
    }
    if (!changed && stat < 1e-9 * scale) {
      out.polished = true;
      out.w = w_exact;
      out.multipliers.setZero();
      for (Eigen::Index i = 0; i < na; ++i) {
        out.multipliers(active[static_cast<std::size_t>(i)]) = sol(n + i);
      }
      break;
    }
  }
  return out;
}

}  // namespace airtube::testing
