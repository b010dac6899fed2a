// Seeded random feasible problems against the dense interior-point reference, every optimal
// solution certified by the independent KKT checker.
#include <catch2/catch.hpp>

#include "airtube/firmware/solver/dual_active_set.hpp"
#include "dense_ocp.hpp"
#include "random_problems.hpp"
#include "solver_instances.hpp"

using namespace airtube;

namespace {

// Debug + sanitizer builds run the dense reference about 30 times slower: fewer problems there.
#if defined(AIRTUBE_SANITIZED_BUILD)
constexpr int kScaleDown = 10;
#else
constexpr int kScaleDown = 1;
#endif

template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void runRandomSuite(int full_count, unsigned seed0, const testing::RandomProblemOptions& opt,
                    double kkt_tol, double ref_tol) {
  using Solver = solver::DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>;
  static Solver solver;  // large: keep it off the stack
  const int count = full_count / kScaleDown;
  int total_active_u = 0, total_active_x = 0, total_violated_soft = 0, compared = 0;
  for (int i = 0; i < count; ++i) {
    const unsigned seed = seed0 + static_cast<unsigned>(i);
    const auto qp = testing::randomProblem<Scalar, NX, NU, N, NXB>(seed, opt);
    REQUIRE(solver.setup(qp));
    solver::SolverSettings<Scalar> settings;
    settings.max_iterations = 4 * Solver::kRows;  // cold starts on random data: many bounds
    const auto status = solver.solve(qp, false, settings);
    INFO("seed " << seed << " status " << solver::toString(status) << " iterations "
                 << solver.info().iterations);
    REQUIRE(status == solver::SolveStatus::kOptimal);
    const auto check =
        testing::checkKkt(qp, solver.solution(), [&](int row) { return solver.multiplier(row); });
    INFO("stationarity " << check.stationarity << " primal " << check.primal << " dual "
                         << check.dual << " complementarity " << check.complementarity
                         << " dynamics " << check.dynamics);
    CHECK(check.worst() < kkt_tol);
    bool converged = false;
    const Eigen::VectorXd ref = testing::referenceSolution(qp, &converged);
    if (!converged) continue;  // the interior point's own failures are counted below
    ++compared;
    Eigen::VectorXd u(N * NU);
    for (int k = 0; k < N; ++k)
      u.segment(k * NU, NU) = solver.solution().u.col(k).template cast<double>();
    CHECK(testing::relativeDistance(u, ref) < ref_tol);
    total_active_u += solver.info().active_input_bounds;
    total_active_x += solver.info().active_state_bounds;
    total_violated_soft += solver.info().saturated_soft;
  }
  // The dense interior point (with crossover) fails on a few strongly degenerate problems; the
  // KKT certificate above still covers those. It must succeed on nearly all.
  INFO("compared with the reference: " << compared << " of " << count);
  CHECK(compared >= count * 9 / 10);
  // The suite is only meaningful if it exercises both kinds of bound.
  INFO("active input bounds " << total_active_u << ", active state bounds " << total_active_x);
  CHECK(total_active_u > count);
  CHECK(total_active_x > count);
  // With light soft weights the suite must also see violated soft bounds.
  if (opt.soft_states && opt.soft_weight < 10) CHECK(total_violated_soft > count);
}

}  // namespace

TEST_CASE("random problems, hard bounds, several sizes (double)", "[solver][random]") {
  const testing::RandomProblemOptions opt;
  runRandomSuite<double, 2, 1, 5, 1, 5>(150, 100, opt, 1e-8, 1e-6);
  runRandomSuite<double, 4, 2, 10, 2, 40>(150, 1000, opt, 1e-8, 1e-6);
  runRandomSuite<double, 6, 3, 20, 3, 60>(100, 2000, opt, 1e-8, 1e-6);
}

TEST_CASE("random problems 12x4, N = 35 (double)", "[solver][random]") {
  testing::RandomProblemOptions opt;
  runRandomSuite<double, 12, 4, 35, 5, 140>(100, 3000, opt, 1e-8, 1e-6);
}

TEST_CASE("random problems with soft state bounds and equalities (double)", "[solver][random]") {
  testing::RandomProblemOptions opt;
  opt.soft_states = true;
  opt.equality_share = 0.1;
  runRandomSuite<double, 4, 2, 10, 2, 40>(150, 4000, opt, 1e-8, 1e-6);
  runRandomSuite<double, 6, 3, 20, 3, 60>(100, 4500, opt, 1e-8, 1e-6);
  opt.equality_share = 0.0;  // (equalities make the dense reference slow at this size)
  runRandomSuite<double, 12, 4, 35, 5, 140>(10, 5000, opt, 1e-8, 1e-6);
}

TEST_CASE("random problems with L1 + L2 soft state bounds", "[solver][random][l2]") {
  // Light L1 weights, so that many soft bounds are violated: with the L2 part the multiplier of
  // a violated row is w1 + w2 * violation (stretched), checked by the KKT certificate and by
  // the dense reference (whose slacks carry the same w1 s + w2 / 2 s^2).
  testing::RandomProblemOptions opt;
  opt.soft_states = true;
  opt.soft_weight = 0.5;
  opt.soft_quadratic = 4.0;
  // A stretched row stays in the working set (it is held at bound + (|lambda| - w1) / w2), so
  // the capacity is every row here.
  runRandomSuite<double, 4, 2, 10, 2, 40>(150, 8000, opt, 1e-8, 1e-6);
  runRandomSuite<float, 4, 2, 10, 2, 40>(60, 9000, opt, 1e-4, 1e-3);
  opt.soft_quadratic = 0.0;  // pure L1 with the same light weights: saturated rows
  runRandomSuite<double, 4, 2, 10, 2, 40>(100, 8700, opt, 1e-8, 1e-6);
}

TEST_CASE("random problems in float", "[solver][random][float]") {
  testing::RandomProblemOptions opt;
  runRandomSuite<float, 4, 2, 10, 2, 40>(100, 6000, opt, 1e-4, 1e-3);
  opt.soft_states = true;
  runRandomSuite<float, 6, 3, 20, 3, 60>(50, 7000, opt, 1e-4, 1e-3);
}

namespace {

/// Directional rows (a tube in a rotated frame): the cold solve as in runRandomSuite, then the
/// same problem warm, which re-factors the working set through the batched unit responses of the
/// directional rows: it must find the same point with no new entering row.
template <typename Scalar, int NX, int NU, int N, int NXB, int MaxActive>
void runDirectionalWarmSuite(int count, unsigned seed0, const testing::RandomProblemOptions& opt,
                             double kkt_tol) {
  using Solver = solver::DualActiveSetSolver<Scalar, NX, NU, N, NXB, MaxActive>;
  static Solver solver;
  int warm_checked = 0;
  for (int i = 0; i < count / kScaleDown; ++i) {
    const unsigned seed = seed0 + static_cast<unsigned>(i);
    const auto qp = testing::randomProblem<Scalar, NX, NU, N, NXB>(seed, opt);
    REQUIRE(qp.isDirectionalRow(0));
    REQUIRE(solver.setup(qp));
    solver::SolverSettings<Scalar> settings;
    settings.max_iterations = 4 * Solver::kRows;
    REQUIRE(solver.solve(qp, false, settings) == solver::SolveStatus::kOptimal);
    const auto cold_u = solver.solution().u;
    if (solver.info().active_state_bounds == 0) continue;
    INFO("seed " << seed);
    REQUIRE(solver.solve(qp, true, settings) == solver::SolveStatus::kOptimal);
    CHECK(solver.info().warm_start_rows > 0);
    CHECK(solver.info().entering_rows == 0);
    const auto check =
        testing::checkKkt(qp, solver.solution(), [&](int row) { return solver.multiplier(row); });
    CHECK(check.worst() < kkt_tol);
    CHECK((solver.solution().u - cold_u).cwiseAbs().maxCoeff() <
          Scalar(kkt_tol) * (1 + cold_u.cwiseAbs().maxCoeff()));
    ++warm_checked;
  }
  CHECK(warm_checked > count / kScaleDown / 2);
}

}  // namespace

TEST_CASE("random problems with directional state rows (a tube in a rotated frame)",
          "[solver][random][directional]") {
  testing::RandomProblemOptions opt;
  opt.directional_rows = true;
  runRandomSuite<double, 4, 2, 10, 2, 40>(100, 11000, opt, 1e-8, 1e-6);
  runRandomSuite<double, 6, 3, 20, 3, 60>(40, 11500, opt, 1e-8, 1e-6);
  runDirectionalWarmSuite<double, 6, 3, 20, 3, 60>(30, 11600, opt, 1e-8);
  runRandomSuite<double, 12, 4, 35, 5, 140>(30, 12000, opt, 1e-8, 1e-6);
  opt.soft_states = true;
  runRandomSuite<float, 6, 3, 20, 3, 60>(30, 12500, opt, 1e-4, 1e-3);
  opt.soft_weight = 0.5;
  opt.soft_quadratic = 4.0;  // violated rows stretched along their direction
  runRandomSuite<double, 4, 2, 10, 2, 40>(60, 13000, opt, 1e-8, 1e-6);
  runDirectionalWarmSuite<double, 4, 2, 10, 2, 40>(30, 13500, opt, 1e-8);
}
