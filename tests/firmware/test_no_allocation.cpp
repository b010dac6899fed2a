// Proves that the firmware's entry points do not touch the heap.
#include <catch2/catch.hpp>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/mixer.hpp"
#include "allocation_counter.hpp"

using namespace airtube::model;

TEST_CASE("the allocation counter sees allocations", "[alloc]") {
  airtube::testing::AllocationCounter counter;
  auto* volatile p = new int(3);
  delete p;
  void* volatile q = std::malloc(64);
  std::free(q);
  CHECK(counter.count() == 2);
}

TEMPLATE_TEST_CASE("vehicle model entry points do not allocate", "[alloc][model]", float, double) {
  using S = TestType;
  airtube::testing::AllocationCounter counter;
  const auto params = VehicleParams<S>::withInertia(InertiaSet::kMotorPointMasses);
  const Vector4<S> hover = hoverForces(params);
  const Vector4<S> wrench = forcesToWrench(params, hover);
  const Vector4<S> back = wrenchToForces(params, wrench);
  const auto cont = continuousLinearModel(params);
  const auto euler = discretize(cont, S(0.1), Discretization::kForwardEuler);
  const auto zoh = discretize(cont, S(0.1), Discretization::kZeroOrderHold);
  const std::size_t allocations = counter.count();
  CHECK(allocations == 0);
  CHECK(back.sum() > 0);  // use the results so nothing is optimised away
  CHECK(euler.a.sum() + zoh.b.sum() != 0);
}

#include "airtube/firmware/solver/flight_solver.hpp"

TEMPLATE_TEST_CASE("the flight solver does not allocate", "[alloc][solver]", float, double) {
  using S = TestType;
  using Qp = airtube::solver::FlightQp<S>;
  static airtube::solver::FlightSolver<S> solver;
  static Qp qp = Qp::unconstrained();
  const auto lin =
      discretize(continuousLinearModel(VehicleParams<S>()), S(0.1), Discretization::kForwardEuler);
  qp.a = lin.a;
  qp.b = lin.b;
  for (int k = 0; k < 35; ++k) qp.c.col(k) = lin.c;
  qp.r_weight *= S(1e-4);
  qp.u_lower.setConstant(0);
  qp.u_upper.setConstant(9000);
  qp.q_linear.row(0).setConstant(S(-20));  // pull east: tilt, so bounds become active
  qp.x_upper.row(0).setConstant(S(5));
  qp.x_soft_weight.setConstant(S(100));
  airtube::testing::AllocationCounter counter;
  const bool factored = solver.setup(qp);
  const auto cold = solver.solve(qp, false);
  solver.shiftWarmStart();
  const auto warm = solver.solve(qp, true);
  const std::size_t allocations = counter.count();
  CHECK(allocations == 0);
  CHECK(factored);
  CHECK(cold == airtube::solver::SolveStatus::kOptimal);
  CHECK(warm == airtube::solver::SolveStatus::kOptimal);
  CHECK(solver.info().active_input_bounds + solver.info().active_state_bounds > 0);
}

#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/route/route_plan.hpp"

namespace {
/// One leg with a rounded corner (a via point at the cruise height).
airtube::route::RouteDescription cornerLeg() {
  airtube::route::RouteDescription route;
  route.num_stops = 2;
  route.stop[1] = {1500, 800, 0};
  route.num_via[1] = 1;
  route.via[1][0] = {0, 800, 100};
  return route;
}
}  // namespace

TEMPLATE_TEST_CASE("the route plan and the controller step do not allocate", "[alloc][control]",
                   float, double) {
  static airtube::route::RoutePlan plan;
  static airtube::control::MpcController<TestType> controller;
  static const airtube::route::RouteDescription route = cornerLeg();
  airtube::testing::AllocationCounter counter;
  const auto built = plan.build(route);
  const auto setup = controller.setup(VehicleParams<double>(), airtube::control::MpcConfig{});
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  double force_sum = 0;
  for (int k = 0; k < 50; ++k) {
    const auto out = controller.step(x, k * 0.1, plan);
    force_sum += out.motor_force_n.sum();
    x(2) += 0.1;  // move a little so each step differs
  }
  const std::size_t allocations = counter.count();
  CHECK(allocations == 0);
  CHECK(built == airtube::route::PlanError::kOk);
  CHECK(setup == airtube::control::SetupError::kOk);
  CHECK(force_sum > 0);
}

TEMPLATE_TEST_CASE("the contouring controller (the progress decision and its QP) does not allocate",
                   "[alloc][control][progress]", float, double) {
  static airtube::route::RoutePlan plan;
  static airtube::control::MpcController<TestType> controller;
  static const airtube::route::RouteDescription route = cornerLeg();
  airtube::control::MpcConfig config;
  config.controller = airtube::control::ControllerKind::kContouring;
  config.tube_radius_m = 10;
  airtube::testing::AllocationCounter counter;
  const auto built = plan.build(route);
  const auto setup = controller.setup(VehicleParams<double>(), config);
  const auto prepared = controller.prepareRoute(plan);
  controller.restartProgress(0);
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  int solved = 0;
  for (int k = 0; k < 300; ++k) {
    const auto out = controller.step(x, k * 0.1, plan);
    solved += out.progress_status == 0 ? 1 : 0;
    // The vehicle where its reference was: the progress climbs on.
    x.head<3>() = controller.referencePosition(1);
    x.segment<3>(3) = controller.referenceVelocity(1);
  }
  const std::size_t allocations = counter.count();
  CHECK(allocations == 0);
  CHECK(built == airtube::route::PlanError::kOk);
  CHECK(setup == airtube::control::SetupError::kOk);
  CHECK(prepared == airtube::control::SetupError::kOk);
  CHECK(solved > 200);
  CHECK(controller.progress().sigmaM() > 20);  // it went up the climb
}

#include "airtube/firmware/app/flight_computer.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/link/route_transfer.hpp"

TEMPLATE_TEST_CASE("the flight core and its serial application do not allocate", "[alloc][core]",
                   float, double) {
  static airtube::app::FlightCore<TestType> core;
  static airtube::route::RouteDescription route;
  route.num_stops = 2;
  route.stop[1] = {1500, 0, 0};
  airtube::testing::AllocationCounter counter;
  core.powerOnReset();
  const auto load = core.loadRoute(route, airtube::control::MpcConfig{}, 2.0);
  airtube::app::CoreCommand c;
  airtube::app::StateSample s;
  int answered = 0;
  for (int k = 0; k < 30; ++k) {
    s.utime_us = k * 100000;
    s.x[2] = 0.1 * k;
    answered += core.onState(s, static_cast<std::uint64_t>(k) * 100000, c) ? 1 : 0;
    core.onTelemetry(s.utime_us, 0x0B);  // one ESC unarmed: the re-arm path too
  }
  // States stop: the failsafe on the core's clock.
  int ticks = 0;
  for (int i = 1; i <= 10; ++i) ticks += core.onTick(3000000 + i * 100000, c) ? 1 : 0;
  // The serial application: a route hand-over with its CRC.
  static airtube::app::FlightComputer<TestType> fc;
  fc.init(airtube::app::Clock{});
  std::uint8_t buf[airtube::link::kMaxFrame], out[1024], payload[airtube::link::kMaxPayload];
  std::size_t sent = 0;
  std::uint8_t seq = 0;
  auto feed = [&](airtube::link::MessageId id, std::size_t n) {
    const std::size_t f = airtube::link::encodeFrame(id, seq++, payload, n, buf, sizeof buf);
    sent += fc.onBytes(buf, f, out, sizeof out);
  };
  feed(airtube::link::MessageId::kRouteLimits,
       airtube::link::limitsMessage(route).encode(payload, sizeof payload));
  for (int i = 0; i < 2; ++i) {
    feed(airtube::link::MessageId::kRouteStop,
         airtube::link::stopMessage(route, i).encode(payload, sizeof payload));
  }
  airtube::link::RouteCommitMsg commit;
  commit.num_stops = 2;
  commit.route_crc = airtube::link::routeCrc32(route, commit);
  feed(airtube::link::MessageId::kRouteCommit, commit.encode(payload, sizeof payload));
  const std::size_t allocations = counter.count();
  CHECK(allocations == 0);
  CHECK(load == airtube::app::RouteLoad::kOk);
  CHECK(answered == 30);
  CHECK(ticks > 0);
  CHECK(core.counters().rearms > 0);
  CHECK(fc.routeReady());
  CHECK(sent > 0);
}
