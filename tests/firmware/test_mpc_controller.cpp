// The MPC controller: set-up checks, a step that tracks the plan, boundary rejection, fallback to
// the shifted plan and the hold.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/model/linear_model.hpp"

using namespace airtube;
using State = Eigen::Matrix<double, 12, 1>;

namespace {

const route::RoutePlan& straightPlan() {
  static route::RoutePlan plan;
  static bool built = false;
  if (!built) {
    route::RouteDescription d;
    d.num_stops = 2;
    d.stop[0] = {0, 0, 0};
    d.stop[1] = {2000, 0, 0};
    d.limits.cruise_speed_mps = 30;
    REQUIRE(plan.build(d) == route::PlanError::kOk);
    built = true;
  }
  return plan;
}

}  // namespace

TEST_CASE("the boundary's state range: each bound refused just past it, taken just inside",
          "[control]") {
  // |position| <= 1e7 m, |velocity| <= 1e3 m/s, |angle| <= 10 rad, |rate| <= 100 rad/s.
  const int first[4] = {model::kPosX, model::kVelX, model::kRoll, model::kRateP};
  const double bound[4] = {1e7, 1e3, 10, 100};
  for (int q = 0; q < 4; ++q) {
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
      x(first[q] + axis) = 0.99 * bound[q];
      CHECK(control::stateInRange(x));
      x(first[q] + axis) = -1.01 * bound[q];
      CHECK_FALSE(control::stateInRange(x));
    }
  }
}

TEMPLATE_TEST_CASE("controller set-up refuses bad configurations", "[control]", float, double) {
  static control::MpcController<TestType> c;
  const model::VehicleParams<double> params;
  control::MpcConfig config;
  config.tube_radius_m = 0.9;  // not above half the 2 m width
  CHECK(c.setup(params, config) == control::SetupError::kBadTube);
  config = control::MpcConfig{};
  config.weights.r_force = 0;
  CHECK(c.setup(params, config) == control::SetupError::kBadWeights);
  config = control::MpcConfig{};
  config.weights.q_position = NAN;
  CHECK(c.setup(params, config) == control::SetupError::kBadWeights);
  config = control::MpcConfig{};
  config.ts_s = 0;
  CHECK(c.setup(params, config) == control::SetupError::kBadPeriod);
  model::VehicleParams<double> bad = params;
  bad.mass_kg = -1;
  CHECK(c.setup(bad, control::MpcConfig{}) == control::SetupError::kBadParams);
  // Not set up: every step is a fallback, never a crash.
  const control::ControlOutput out = c.step(State::Zero(), 0, straightPlan());
  CHECK(out.fallback);
  CHECK(c.setup(params, control::MpcConfig{}) == control::SetupError::kOk);
}

TEMPLATE_TEST_CASE("the controller tracks the plan on its own linear model", "[control]", float,
                   double) {
  static control::MpcController<TestType> c;
  const model::VehicleParams<double> params;
  control::MpcConfig config;
  config.tube_radius_m = 10;
  REQUIRE(c.setup(params, config) == control::SetupError::kOk);
  const auto lin = model::discretize(model::continuousLinearModel(params), 0.1,
                                     model::Discretization::kForwardEuler);
  const route::RoutePlan& plan = straightPlan();
  State x = State::Zero();
  double worst = 0;
  int fallbacks = 0;
  for (int k = 0; k * 0.1 < plan.durationS() + 10; ++k) {  // 10 s to settle on the ground
    const control::ControlOutput out = c.step(x, k * 0.1, plan);
    fallbacks += out.fallback ? 1 : 0;
    CHECK(out.motor_force_n.minCoeff() >= 0);
    CHECK(out.motor_force_n.maxCoeff() <= 9000);
    x = lin.a * x + lin.b * out.motor_force_n + lin.c;
    const route::ReferenceSample r = plan.sample((k + 1) * 0.1);
    worst = std::max(worst,
                     (x.head<3>() - Eigen::Vector3d(r.position_m.x, r.position_m.y, r.position_m.z))
                         .cwiseAbs()
                         .maxCoeff());
  }
  CHECK(fallbacks == 0);
  // Measured 1.82 m (float and double) on the controller's own model: the plan's take-off, turn
  // into cruise and landing, tracked at least force. The 9 m box of the 10 m tube is far looser,
  // so the tracking itself is what is asserted here.
  CHECK(worst < 2.5);
  CHECK(worst > 0.5);  // not trivially exact: the cost trades tracking for rotor force
  CHECK((x.head<3>() - Eigen::Vector3d(2000, 0, 0)).norm() < 0.5);  // landed at the stop
}

TEMPLATE_TEST_CASE(
    "offset-free: constant force and torque offsets are estimated in full and leave "
    "no steady error",
    "[control][disturbance]", float, double) {
  // The controller's own linear model plus what it does not know: 0.9 m/s^2 down (about 10 %
  // more mass), 0.4 m/s^2 east, and 0.01 rad/s^2 of roll torque (motors of unequal thrust). The
  // estimate must converge to the whole offset (not to a share of it), and the vehicle must
  // hover on the reference: the input and attitude targets move with the estimate.
  static control::MpcController<TestType> c;
  const model::VehicleParams<double> params;
  control::MpcConfig config;
  config.tube_radius_m = 10;
  REQUIRE(c.setup(params, config) == control::SetupError::kOk);
  static route::RoutePlan plan;
  route::RouteDescription d;
  d.num_stops = 2;
  d.stop[1] = {2000, 0, 0};
  d.limits.settle_s = 60;  // a long hover above the first stop
  REQUIRE(plan.build(d) == route::PlanError::kOk);
  const auto lin = model::discretize(model::continuousLinearModel(params), 0.1,
                                     model::Discretization::kForwardEuler);
  const Eigen::Vector3d offset_mps2(0.4, 0, -0.9);
  const double roll_torque_radps2 = 0.01;
  // The hover above the first stop (the plan's settle time): the whole horizon inside it.
  const double t_hold_s = plan.primitive(1).t_start_s;
  REQUIRE(plan.primitive(1).kind == route::PrimitiveKind::kHold);
  State x = State::Zero();
  x(2) = 100;
  for (int k = 0; k < 300; ++k) {
    const control::ControlOutput out = c.step(x, t_hold_s + 10, plan);
    REQUIRE_FALSE(out.fallback);
    x = lin.a * x + lin.b * out.motor_force_n + lin.c;
    x.segment<3>(3) += 0.1 * offset_mps2;
    x(9) += 0.1 * roll_torque_radps2;
  }
  CHECK(c.disturbance()(2) == Approx(-0.9).margin(0.01));
  CHECK(c.disturbance()(0) == Approx(0.4).margin(0.01));
  // Steady: on the hover point within centimetres, and still.
  CHECK(std::fabs(x(2) - 100) < 0.05);
  CHECK(std::fabs(x(0)) < 0.05);
  CHECK(x.segment<3>(3).norm() < 0.05);
}

TEST_CASE("bad state is rejected, the shifted plan flies on, and the controller holds",
          "[control]") {
  static control::MpcController<double> c;
  const model::VehicleParams<double> params;
  control::MpcConfig config;
  config.max_consecutive_fallbacks = 3;
  REQUIRE(c.setup(params, config) == control::SetupError::kOk);
  const route::RoutePlan& plan = straightPlan();
  State x = State::Zero();
  x(2) = 50;
  const control::ControlOutput good = c.step(x, 20.0, plan);
  REQUIRE_FALSE(good.fallback);
  const Eigen::Vector4d planned_1 = c.solver().solution().u.col(1).cast<double>();
  const Eigen::Vector4d planned_2 = c.solver().solution().u.col(2).cast<double>();

  State bad = x;
  bad(4) = NAN;
  control::ControlOutput out = c.step(bad, 20.1, plan);
  CHECK(out.fallback);
  CHECK(out.input_rejected);
  CHECK(out.consecutive_fallbacks == 1);
  CHECK((out.motor_force_n - planned_1).norm() < 1e-9);  // the plan, one stage on
  bad(4) = 0;
  bad(0) = 1e9;  // out of range
  out = c.step(bad, 20.2, plan);
  CHECK(out.input_rejected);
  CHECK((out.motor_force_n - planned_2).norm() < 1e-9);
  out = c.step(x, NAN, plan);
  CHECK(out.input_rejected);
  CHECK_FALSE(out.holding);
  out = c.step(bad, 20.4, plan);
  CHECK(out.consecutive_fallbacks == 4);
  CHECK(out.holding);  // more than 3 in a row
  // In hold the reference is frozen: a good state gives an optimal solve toward the hold point,
  // and the plan's time no longer matters.
  out = c.step(x, 40.0, plan);
  CHECK_FALSE(out.fallback);
  CHECK(out.holding);
  CHECK((c.referencePosition(solver::kFlightHorizon) - c.referencePosition(0)).norm() < 1e-9);
  c.reset();
  CHECK_FALSE(c.holding());
}

#include "airtube/firmware/solver/flight_solver.hpp"

TEST_CASE("a solve that fails keeps the warm start it was given", "[solver][warm]") {
  using Qp = airtube::solver::FlightQp<double>;
  static airtube::solver::FlightSolver<double> solver;
  static Qp qp = Qp::unconstrained();
  const auto lin = airtube::model::discretize(
      airtube::model::continuousLinearModel(airtube::model::VehicleParams<double>()), 0.1,
      airtube::model::Discretization::kForwardEuler);
  qp.a = lin.a;
  qp.b = lin.b;
  for (int k = 0; k < 35; ++k) qp.c.col(k) = lin.c;
  qp.r_weight *= 1e-4;
  qp.u_lower.setConstant(0);
  qp.u_upper.setConstant(9000);
  qp.x_upper.row(0).setConstant(5);
  qp.x_soft_weight.setConstant(100);
  REQUIRE(solver.setup(qp));
  auto firstSolve = [&]() {
    solver.clearWarmStart();
    qp.q_linear.row(0).setConstant(-20);  // pull east against the 5 m bound
    REQUIRE(solver.solve(qp, false) == airtube::solver::SolveStatus::kOptimal);
    solver.shiftWarmStart();
    qp.q_linear.row(0).setConstant(-40);  // the next problem pulls harder: work for the solver
  };
  // Reference: the warm solve of the second problem.
  firstSolve();
  REQUIRE(solver.solve(qp, true) == airtube::solver::SolveStatus::kOptimal);
  const int reference_iterations = solver.info().iterations;
  const Eigen::Vector4d reference_u = solver.solution().u.col(0);
  REQUIRE(reference_iterations > 1);
  // The same, but first a solve with a cap of one pass fails; with its warm start restored the
  // retry does exactly what the reference did.
  firstSolve();
  airtube::solver::SolverSettings<double> capped;
  capped.max_iterations = 1;
  REQUIRE(solver.solve(qp, true, capped) == airtube::solver::SolveStatus::kIterationLimit);
  solver.restoreWarmStart();
  REQUIRE(solver.solve(qp, true) == airtube::solver::SolveStatus::kOptimal);
  CHECK(solver.info().iterations == reference_iterations);
  CHECK((solver.solution().u.col(0) - reference_u).norm() == 0.0);
}

TEST_CASE("the controller's failure statuses are forced and each falls back to a safe command",
          "[control]") {
  const model::VehicleParams<double> params;
  const route::RoutePlan& plan = straightPlan();
  State x = State::Zero();
  x(2) = 50;
  x(3) = 8;  // 8 m/s east at 50 m: every bound and weight has work to do
  auto check_fallback = [&](const control::ControlOutput& out, solver::SolveStatus status) {
    INFO("status " << solver::toString(out.status));
    CHECK(out.status == status);
    CHECK(out.fallback);
    CHECK(out.motor_force_n.allFinite());
    CHECK(out.motor_force_n.minCoeff() >= params.motor_force_min_n);
    CHECK(out.motor_force_n.maxCoeff() <= params.motor_force_max_n);
  };
  SECTION("iteration limit") {
    static control::MpcController<double> c;
    control::MpcConfig config;
    config.max_iterations = 1;
    REQUIRE(c.setup(params, config) == control::SetupError::kOk);
    check_fallback(c.step(x, 20.0, plan), solver::SolveStatus::kIterationLimit);
  }
  SECTION("working set full") {
    static control::MpcController<double> c;
    control::MpcConfig config;
    REQUIRE(c.setup(params, config) == control::SetupError::kOk);
    State falling = x;
    falling(5) = -40;  // falling at 40 m/s: every motor at its maximum for most of the horizon
    const control::ControlOutput out = c.step(falling, 20.0, plan);
    INFO("working set " << out.working_set_size << " of " << solver::kFlightMaxActive);
    check_fallback(out, solver::SolveStatus::kWorkingSetFull);
  }
  SECTION("a problem the solver refuses") {
    // (kNumericalFailure, a factorisation that fails, cannot be reached through the controller's
    // checked set-up; the solver's own test forces it with an indefinite weight, and every
    // status but kOptimal takes this same fallback path.)
    static control::MpcController<double> c;
    control::MpcConfig config;
    REQUIRE(c.setup(params, config) == control::SetupError::kOk);
    State huge = x;
    huge(3) = 1e300;  // finite, but past what the solver's data checks accept
    check_fallback(c.step(huge, 20.0, plan), solver::SolveStatus::kInvalidProblem);
  }
}
