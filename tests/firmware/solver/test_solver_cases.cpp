// Degenerate and hard cases, warm starts, the iteration cap, bad input, determinism.
#include <catch2/catch.hpp>
#include <cstring>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/solver/dual_active_set.hpp"
#include "dense_ocp.hpp"
#include "random_problems.hpp"
#include "solver_instances.hpp"

using namespace airtube;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A double integrator per axis (position, velocity), one force: x(k+1) = A x + B u + c.
using Di = solver::OcpQp<double, 2, 1, 20, 1>;
using DiSolver = solver::DualActiveSetSolver<double, 2, 1, 20, 1, 20>;

Di doubleIntegrator() {
  Di qp = Di::unconstrained();
  qp.a << 1, 0.1, 0, 1;
  qp.b << 0.005, 0.1;
  qp.q_weight = Eigen::Vector2d(1.0, 0.1).asDiagonal();
  qp.p_terminal = qp.q_weight;
  qp.r_weight << 0.01;
  qp.x0 << 2.0, 0.0;
  qp.u_lower.setConstant(-3.0);
  qp.u_upper.setConstant(3.0);
  return qp;
}

template <typename Solver, typename Qp>
testing::KktCheck kktOf(const Solver& s, const Qp& qp) {
  return testing::checkKkt(qp, s.solution(), [&](int row) { return s.multiplier(row); });
}

}  // namespace

TEST_CASE("a state bound active at many consecutive stages (riding the floor)", "[solver]") {
  Di qp = doubleIntegrator();
  qp.q_linear.row(0).setConstant(20.0);  // pulls the position below zero ...
  qp.q_linear(0, 0) = 0;
  qp.x0 << 0.5, 0.0;
  qp.x_lower.setConstant(0.0);  // ... onto the floor
  static DiSolver s;
  REQUIRE(s.setup(qp));
  REQUIRE(s.solve(qp, false) == solver::SolveStatus::kOptimal);
  int on_floor = 0;
  for (int k = 1; k <= 20; ++k) on_floor += std::abs(s.solution().x(0, k)) < 1e-9 ? 1 : 0;
  CHECK(on_floor >= 12);
  CHECK(kktOf(s, qp).worst() < 1e-8);
  bool converged = false;
  const Eigen::VectorXd ref = testing::referenceSolution(qp, &converged);
  REQUIRE(converged);
  CHECK(testing::relativeDistance(Eigen::VectorXd(s.solution().u.transpose()), ref) < 1e-6);
}

TEST_CASE("lower == upper on inputs is an equality", "[solver]") {
  Di qp = doubleIntegrator();
  for (int k = 0; k < 20; k += 3) qp.u_lower(0, k) = qp.u_upper(0, k) = 0.5;
  static DiSolver s;
  REQUIRE(s.setup(qp));
  REQUIRE(s.solve(qp, false) == solver::SolveStatus::kOptimal);
  for (int k = 0; k < 20; k += 3) CHECK(s.solution().u(0, k) == Approx(0.5).margin(1e-12));
  CHECK(kktOf(s, qp).worst() < 1e-8);
}

TEST_CASE("duplicated and redundant bounds", "[solver]") {
  // The same state component bounded twice (identical rows) plus a bound that the input
  // limits already imply: the working set must stay independent.
  using Qp = solver::OcpQp<double, 2, 1, 20, 3>;
  Qp qp = Qp::unconstrained();
  const Di base = doubleIntegrator();
  qp.a = base.a;
  qp.b = base.b;
  qp.q_weight = base.q_weight;
  qp.p_terminal = base.p_terminal;
  qp.r_weight = base.r_weight;
  qp.x0 = base.x0;
  qp.u_lower = base.u_lower;
  qp.u_upper = base.u_upper;
  qp.q_linear.row(0).setConstant(20.0);
  qp.x0 << 0.5, 0.0;
  qp.state_bound_index[0] = 0;
  qp.state_bound_index[1] = 0;
  qp.state_bound_index[2] = 1;
  qp.x_lower.row(0).setConstant(0.0);
  qp.x_lower.row(1).setConstant(0.0);
  qp.x_lower.row(2).setConstant(-100.0);  // |v| <= 0.3 k never reaches it: redundant
  static solver::DualActiveSetSolver<double, 2, 1, 20, 3, 20> s;
  REQUIRE(s.setup(qp));
  REQUIRE(s.solve(qp, false) == solver::SolveStatus::kOptimal);
  CHECK(kktOf(s, qp).worst() < 1e-8);
  bool converged = false;
  const Eigen::VectorXd ref = testing::referenceSolution(qp, &converged);
  REQUIRE(converged);
  CHECK(testing::relativeDistance(Eigen::VectorXd(s.solution().u.transpose()), ref) < 1e-6);
  // Only one of each duplicated pair can be in the working set.
  for (int k = 1; k <= 20; ++k) {
    const int r0 = 20 + (k - 1) * 3, r1 = r0 + 1;
    CHECK_FALSE((s.rowStatus(r0) == solver::RowStatus::kLower &&
                 s.rowStatus(r1) == solver::RowStatus::kLower));
  }
}

TEST_CASE("hard-infeasible bounds are reported; soft ones give the least violation", "[solver]") {
  Di qp = doubleIntegrator();
  qp.x_upper(0, 4) = -5.0;  // from x = 2 at rest, |u| <= 3: unreachable in 5 steps
  static DiSolver s;
  REQUIRE(s.setup(qp));
  CHECK(s.solve(qp, false) == solver::SolveStatus::kInfeasible);
  CHECK(s.solution().u.allFinite());

  qp.x_soft_weight.setConstant(1e4);
  REQUIRE(s.solve(qp, false) == solver::SolveStatus::kOptimal);
  // Least violation: with a large weight, full braking power toward the bound.
  for (int k = 0; k < 4; ++k) CHECK(s.solution().u(0, k) == Approx(-3.0).margin(1e-9));
  CHECK(s.info().saturated_soft == 1);
  CHECK(s.info().max_soft_violation > 6.0);
  CHECK(kktOf(s, qp).worst() < 1e-8);
}

TEST_CASE("the KKT checker refuses a soft bound violated with the wrong multiplier", "[solver]") {
  // The least-violation solution above: certified. The same point with the violated row's
  // multiplier made tiny, or zero, or twice the penalty's slope: refused, each by metres' worth.
  Di qp = doubleIntegrator();
  qp.x_upper(0, 4) = -5.0;
  qp.x_soft_weight.setConstant(1e4);
  static DiSolver s;
  REQUIRE(s.setup(qp));
  REQUIRE(s.solve(qp, false) == solver::SolveStatus::kOptimal);
  REQUIRE(s.info().max_soft_violation > 6.0);
  int violated_row = -1;
  for (int row = 0; row < DiSolver::kRows; ++row) {
    const solver::RowStatus st = s.rowStatus(row);
    if (st == solver::RowStatus::kSaturatedUpper || st == solver::RowStatus::kSaturatedLower) {
      violated_row = row;
    }
  }
  REQUIRE(violated_row >= 0);
  auto with = [&](double factor) {
    return testing::checkKkt(qp, s.solution(), [&](int row) {
      return row == violated_row ? factor * s.multiplier(row) : s.multiplier(row);
    });
  };
  CHECK(with(1.0).worst() < 1e-8);
  CHECK(with(1e-6).complementarity > 0.1);
  CHECK(with(2.0).complementarity > 0.1);
  CHECK(with(0.0).worst() > 0.1);
}

TEST_CASE("soft bounds equal hard ones whenever those are feasible", "[solver]") {
  for (unsigned seed = 0; seed < 40; ++seed) {
    auto hard = testing::randomProblem<double, 4, 2, 10, 2>(seed + 900);
    auto soft = hard;
    soft.x_soft_weight.setConstant(1e5);  // above every hard multiplier
    static solver::DualActiveSetSolver<double, 4, 2, 10, 2, 40> s;
    REQUIRE(s.setup(hard));
    solver::SolverSettings<double> settings;
    settings.max_iterations = 1000;
    REQUIRE(s.solve(hard, false, settings) == solver::SolveStatus::kOptimal);
    const auto u_hard = s.solution().u;
    REQUIRE(s.solve(soft, false, settings) == solver::SolveStatus::kOptimal);
    CHECK((s.solution().u - u_hard).cwiseAbs().maxCoeff() < 1e-8);
    CHECK(s.info().saturated_soft == 0);
  }
}

TEST_CASE("zero-weight attitude states on the quadcopter model", "[solver]") {
  using Qp = solver::OcpQp<double, 12, 4, 35, 5>;
  const model::VehicleParams<double> params;
  const auto lin = model::discretize(model::continuousLinearModel(params), 0.1,
                                     model::Discretization::kForwardEuler);
  Qp qp = Qp::unconstrained();
  qp.a = lin.a;
  qp.b = lin.b;
  qp.q_weight.setZero();
  qp.q_weight.diagonal().head<6>().setOnes();  // position, velocity; angles and rates: zero
  qp.p_terminal = qp.q_weight;
  qp.r_weight = 1e-4 * Eigen::Matrix4d::Identity();
  for (int k = 0; k < 35; ++k) {
    qp.c.col(k) = lin.c;
    qp.r_linear.col(k).setConstant(-1e-4 * params.hoverForcePerMotorN());
  }
  qp.x0.setZero();
  qp.x0(2) = 100;
  // Track a point 30 m east, 10 m tube per axis, motor limits.
  for (int k = 1; k <= 35; ++k) qp.q_linear(0, k) = -30.0;
  qp.q_linear(0, 35) = -30.0;
  qp.u_lower.setConstant(0.0);
  qp.u_upper.setConstant(9000.0);
  int idx[5] = {0, 1, 2, 6, 7};
  for (int j = 0; j < 5; ++j) qp.state_bound_index[j] = idx[j];
  const double deg30 = 30.0 * M_PI / 180.0;
  for (int k = 0; k < 35; ++k) {
    qp.x_lower.col(k) << -9, -9, 91, -deg30, -deg30;
    qp.x_upper.col(k) << 9, 9, 109, deg30, deg30;
  }
  qp.x_soft_weight.setConstant(1e3);
  static solver::DualActiveSetSolver<double, 12, 4, 35, 5, 140> s;
  REQUIRE(s.setup(qp));
  REQUIRE(s.solve(qp, false) == solver::SolveStatus::kOptimal);
  CHECK(s.info().active_state_bounds > 0);
  CHECK(kktOf(s, qp).worst() < 1e-8);
  bool converged = false;
  const Eigen::VectorXd ref = testing::referenceSolution(qp, &converged);
  REQUIRE(converged);
  Eigen::VectorXd u(140);
  for (int k = 0; k < 35; ++k) u.segment<4>(4 * k) = s.solution().u.col(k);
  CHECK(testing::relativeDistance(u, ref) < 1e-6);
}

TEST_CASE("warm start from the solution gives the cold solution", "[solver][warm]") {
  static solver::DualActiveSetSolver<double, 6, 3, 20, 3, 60> s;
  solver::SolverSettings<double> settings;
  settings.max_iterations = 2000;
  for (unsigned seed = 0; seed < 30; ++seed) {
    auto qp = testing::randomProblem<double, 6, 3, 20, 3>(seed + 77);
    REQUIRE(s.setup(qp));
    REQUIRE(s.solve(qp, false, settings) == solver::SolveStatus::kOptimal);
    const auto cold = s.solution();
    const int cold_iterations = s.info().iterations;
    REQUIRE(s.solve(qp, true, settings) == solver::SolveStatus::kOptimal);
    CHECK((s.solution().u - cold.u).cwiseAbs().maxCoeff() < 1e-9);
    // Re-factoring the working set costs one pass a row, but no add/drop search.
    CHECK(s.info().iterations <= cold_iterations);
    // A perturbed problem, warm from the shifted set, still reaches the cold answer.
    qp.x0 += 0.05 * Eigen::Matrix<double, 6, 1>::Ones();
    s.shiftWarmStart();
    REQUIRE(s.solve(qp, true, settings) == solver::SolveStatus::kOptimal);
    const auto warm = s.solution();
    REQUIRE(s.solve(qp, false, settings) == solver::SolveStatus::kOptimal);
    CHECK((s.solution().u - warm.u).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("MPC warm start: an active set anchored to the horizon's end is kept, not shifted",
          "[solver][warm]") {
  // The same problem every period, with a terminal point (an equality at stage N) that needs the
  // input bounds at the start: the active set does not move with time, so the shifted guess is
  // wrong and the unshifted one exact. The solver learns that from one solve.
  Di qp = doubleIntegrator();
  qp.x0 << 0.0, 0.0;
  qp.x_lower(0, 19) = 4.0;
  qp.x_upper(0, 19) = 4.0;
  static DiSolver warm, cold;
  REQUIRE(warm.setup(qp));
  REQUIRE(cold.setup(qp));
  REQUIRE(cold.solve(qp, false) == solver::SolveStatus::kOptimal);
  REQUIRE(cold.info().active_input_bounds > 3);
  REQUIRE(cold.info().active_input_bounds < 18);  // only part of the horizon: a shift matters
  INFO("active input bounds " << cold.info().active_input_bounds);
  REQUIRE(warm.solve(qp, false) == solver::SolveStatus::kOptimal);
  for (int period = 1; period <= 5; ++period) {
    warm.shiftWarmStart();
    REQUIRE(warm.solve(qp, true) == solver::SolveStatus::kOptimal);
    CHECK((warm.solution().u - cold.solution().u).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(kktOf(warm, qp).worst() < 1e-8);
    if (period == 1) {
      // The shifted guess (accelerate one stage less, brake one stage more) held a row too many.
      CHECK(warm.info().warm_start_rows > warm.info().working_set_size);
    } else {
      // The kept working set was the answer: one pass per row to factor it, nothing else.
      CHECK(warm.info().entering_rows == 0);
      CHECK(warm.info().iterations == warm.info().working_set_size);
    }
  }
  // A problem that moves with time again (the state advances along the plan): the solver goes
  // back to shifting and still reaches the cold answers.
  qp.x_lower(0, 19) = -kInf;
  qp.x_upper(0, 19) = kInf;
  qp.x_upper.row(0).setConstant(1.0);
  qp.q_linear.row(0).setConstant(-3.0);
  for (int period = 0; period < 8; ++period) {
    REQUIRE(cold.solve(qp, false) == solver::SolveStatus::kOptimal);
    warm.shiftWarmStart();
    REQUIRE(warm.solve(qp, true) == solver::SolveStatus::kOptimal);
    CHECK((warm.solution().u - cold.solution().u).cwiseAbs().maxCoeff() < 1e-9);
    qp.x0 = cold.solution().x.col(1);
  }
}

TEST_CASE("MPC warm start: a held block that grows toward the present has its front extended",
          "[solver][warm]") {
  // A speed limit that starts two stages earlier every period (a zone reached sooner each
  // step) and a pull far ahead: the speed is held at the limit from the limit's first stage on,
  // and that block's front runs one stage ahead of the shift every period. Once the solver has
  // seen that lead, the warm start holds the extended front too (the shifted guess alone misses
  // the front row every period). Every warm answer is the cold one.
  Di qp = doubleIntegrator();
  qp.state_bound_index[0] = 1;  // the bound is on the speed
  qp.x0 << 0.0, 0.0;
  qp.q_linear.row(0).setConstant(-40.0);  // pulls the position far ahead
  qp.q_linear(0, 0) = 0;
  qp.u_lower.setConstant(-1e3);
  qp.u_upper.setConstant(1e3);
  static DiSolver warm, cold;
  auto limit_from = [&](int first_stage) {
    for (int k = 1; k <= 20; ++k) qp.x_upper(0, k - 1) = k >= first_stage ? 1.0 : kInf;
  };
  limit_from(18);
  REQUIRE(warm.setup(qp));
  REQUIRE(cold.setup(qp));
  REQUIRE(warm.solve(qp, false) == solver::SolveStatus::kOptimal);
  int first = 18;
  for (int period = 1; period <= 5; ++period) {
    first -= 2;
    limit_from(first);
    REQUIRE(cold.solve(qp, false) == solver::SolveStatus::kOptimal);
    warm.shiftWarmStart();
    REQUIRE(warm.solve(qp, true) == solver::SolveStatus::kOptimal);
    INFO("period " << period << ": limit from stage " << first << ", warm rows "
                   << warm.info().warm_start_rows << ", entering " << warm.info().entering_rows
                   << ", working set " << warm.info().working_set_size);
    CHECK((warm.solution().u - cold.solution().u).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(kktOf(warm, qp).worst() < 1e-8);
    if (period == 1) CHECK(warm.info().entering_rows >= 1);  // the lead is not known yet
  }
  // By the last period the block is the whole tail, stages 8-20, its front two stages ahead of
  // the last one's (10): the shifted guess starts it at 9, the extension at 8, the answer's.
  CHECK(warm.info().working_set_size == 13);
  CHECK(warm.info().warm_start_rows == 13);
  CHECK(warm.info().entering_rows == 0);
}

TEST_CASE("more inputs than states (one response a sweep), warm and cold", "[solver][warm]") {
  // 1 state, 2 inputs: the warm start's responses do not fit a state column, so they are
  // computed one at a time in the response's input block.
  using Qp = solver::OcpQp<double, 1, 2, 8, 1>;
  static solver::DualActiveSetSolver<double, 1, 2, 8, 1, 24> s;
  Qp qp = Qp::unconstrained();
  qp.a << 1.0;
  qp.b << 0.1, 0.05;
  qp.r_weight << 1.0, 0.2, 0.2, 2.0;
  qp.x0 << 0.0;
  qp.q_linear.setConstant(-4.0);  // pushes the state up ...
  qp.x_upper.setConstant(0.3);    // ... against its bound
  qp.u_lower.setConstant(-1.0);
  qp.u_upper.setConstant(1.0);
  REQUIRE(s.setup(qp));
  REQUIRE(s.solve(qp, false) == solver::SolveStatus::kOptimal);
  const auto cold = s.solution();
  CHECK(s.info().active_state_bounds + s.info().active_input_bounds > 3);
  CHECK(kktOf(s, qp).worst() < 1e-8);
  bool converged = false;
  const Eigen::VectorXd ref = testing::referenceSolution(qp, &converged);
  REQUIRE(converged);
  Eigen::VectorXd u(16);
  for (int k = 0; k < 8; ++k) u.segment<2>(2 * k) = cold.u.col(k);
  CHECK(testing::relativeDistance(u, ref) < 1e-6);
  REQUIRE(s.solve(qp, true) == solver::SolveStatus::kOptimal);
  CHECK(s.info().warm_start_passes == s.info().warm_start_rows);  // one a sweep
  CHECK((s.solution().u - cold.u).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("the iteration cap is respected and the iterate is usable", "[solver]") {
  auto qp = testing::randomProblem<double, 6, 3, 20, 3>(5);
  static solver::DualActiveSetSolver<double, 6, 3, 20, 3, 60> s;
  REQUIRE(s.setup(qp));
  solver::SolverSettings<double> settings;
  settings.max_iterations = 3;
  CHECK(s.solve(qp, false, settings) == solver::SolveStatus::kIterationLimit);
  CHECK(s.info().iterations <= 3);
  CHECK(s.solution().u.allFinite());
  CHECK(s.solution().x.allFinite());
  // The iterate still satisfies the dynamics and its multipliers are dual feasible.
  const auto check = kktOf(s, qp);
  CHECK(check.dynamics < 1e-12);
  CHECK(check.dual < 1e-12);
  CHECK(s.info().kkt.primal > 0);  // honest: it is not feasible yet
}

TEST_CASE("bad input is rejected, never NaN out", "[solver]") {
  Di qp = doubleIntegrator();
  static DiSolver s;
  REQUIRE(s.setup(qp));
  Di bad = qp;
  bad.x0(1) = std::nan("");
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  CHECK(s.solution().u.allFinite());
  bad = qp;
  bad.u_lower(0, 3) = 4.0;  // above the upper bound 3
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  bad = qp;
  bad.x_soft_weight(0, 2) = -1.0;
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  bad = qp;
  bad.state_bound_index[0] = 7;
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  bad = qp;
  bad.x_lower(0, 4) = std::nan("");  // a NaN bound, also when the solve is warm
  CHECK(s.solve(bad, true) == solver::SolveStatus::kInvalidProblem);
  bad = qp;
  bad.u_upper(0, 2) = -kInf;  // no value can meet it
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  // Equal infinite bounds: no value meets them either (their difference is NaN).
  bad = qp;
  bad.x_lower(0, 1) = kInf;
  bad.x_upper(0, 1) = kInf;
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  bad = qp;
  bad.u_lower(0, 1) = -kInf;
  bad.u_upper(0, 1) = -kInf;
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  // A row free on both sides is valid: it never enters.
  Di free_row = qp;
  free_row.x_lower(0, 1) = -kInf;
  free_row.x_upper(0, 1) = kInf;
  free_row.u_lower(0, 1) = -kInf;
  free_row.u_upper(0, 1) = kInf;
  CHECK(s.solve(free_row, false) == solver::SolveStatus::kOptimal);
  bad = qp;
  bad.x_soft_weight(0, 7) = std::nan("");
  CHECK(s.solve(bad, false) == solver::SolveStatus::kInvalidProblem);
  CHECK(s.solve(qp, true) == solver::SolveStatus::kOptimal);  // and it recovers
  Di indefinite = qp;
  indefinite.r_weight << -1.0;
  CHECK_FALSE(s.setup(indefinite));
  CHECK(s.solve(indefinite, false) == solver::SolveStatus::kNumericalFailure);
}

TEST_CASE("solves are bitwise deterministic", "[solver]") {
  auto qp = testing::randomProblem<double, 12, 4, 35, 5>(42);
  static solver::DualActiveSetSolver<double, 12, 4, 35, 5, 140> a, b;
  solver::SolverSettings<double> settings;
  settings.max_iterations = 4000;
  REQUIRE(a.setup(qp));
  REQUIRE(b.setup(qp));
  REQUIRE(a.solve(qp, false, settings) == solver::SolveStatus::kOptimal);
  REQUIRE(b.solve(qp, false, settings) == solver::SolveStatus::kOptimal);
  CHECK(std::memcmp(a.solution().u.data(), b.solution().u.data(), sizeof(double) * 140) == 0);
  CHECK(std::memcmp(a.solution().x.data(), b.solution().x.data(), sizeof(double) * 432) == 0);
  CHECK(a.info().iterations == b.info().iterations);
}

TEST_CASE("warm start: a soft row held past its weight saturates rather than leaving",
          "[solver][warm]") {
  // A soft floor at the last stage (L1 weight 10) under a pull of c: held with multiplier -c up
  // to c = 10, violated (saturated at -10) beyond. From the answer at c = 8, a warm start at
  // c = 12 holds the row with multiplier -12: just past its weight, so it starts saturated, and
  // that is the answer (no entering row). At c = 25 the held multiplier (-25) is far past it:
  // the guess is taken as wrong there, the row leaves and enters again.
  Di qp = doubleIntegrator();
  qp.x0 << 0.0, 0.0;
  qp.x_lower(0, 19) = 0.0;
  qp.x_soft_weight(0, 19) = 10.0;
  constexpr int kFloorRow = 20 + 19;  // after the 20 input rows: the state row of stage 20
  static DiSolver warm, cold;
  REQUIRE(warm.setup(qp));
  REQUIRE(cold.setup(qp));
  for (const double pull : {12.0, 25.0}) {
    qp.q_linear(0, 20) = 8.0;
    REQUIRE(warm.solve(qp, false) == solver::SolveStatus::kOptimal);
    REQUIRE(warm.rowStatus(kFloorRow) == solver::RowStatus::kLower);
    qp.q_linear(0, 20) = pull;
    REQUIRE(cold.solve(qp, false) == solver::SolveStatus::kOptimal);
    REQUIRE(warm.solve(qp, true) == solver::SolveStatus::kOptimal);
    INFO("pull " << pull << ": entering " << warm.info().entering_rows);
    CHECK(warm.rowStatus(kFloorRow) == solver::RowStatus::kSaturatedLower);
    CHECK(warm.multiplier(kFloorRow) == -10.0);
    CHECK((warm.solution().u - cold.solution().u).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(kktOf(warm, qp).worst() < 1e-8);
    if (pull == 12.0) CHECK(warm.info().entering_rows == 0);
    if (pull == 25.0) CHECK(warm.info().entering_rows >= 1);
  }
}
