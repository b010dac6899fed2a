// The MPC of the seed paper's vehicle (800 kg, four rotors on 3 m arms) on a route of two stops,
// set up from the installed library alone: one control step from rest on the ground, checked by
// the solver's own KKT report. Prints what it found (not on a bare-metal build: newlib's printf
// allocates); exit 0 when the step is certified.
#include <cmath>
#include <cstdlib>
#include <cstring>
#ifndef AIRTUBE_CONSUMER_BARE
#include <cstdio>
#define AIRTUBE_SAY(...) std::fprintf(stderr, __VA_ARGS__)
#else
#define AIRTUBE_SAY(...) static_cast<void>(0)
#endif

#include "airtube/firmware/control/mpc_controller.hpp"
#include "airtube/firmware/route/route_plan.hpp"

// The precision the installed library was built for (the Cortex-M4F's is float only).
#ifndef AIRTUBE_CONSUMER_SCALAR
#define AIRTUBE_CONSUMER_SCALAR double
#endif
using Scalar = AIRTUBE_CONSUMER_SCALAR;

#ifdef AIRTUBE_BOARD_PLACES_SOLVER
// A library built for a board that places the solver (the F405's core-coupled RAM): the image
// defines it, here as a plain static.
namespace {
airtube::solver::FlightSolver<Scalar> g_solver;
}
airtube::solver::FlightSolver<Scalar>& airtube::control::placedFlightSolver(Scalar) {
  return g_solver;
}
#endif

namespace {

airtube::route::RouteDescription twoStops() {
  airtube::route::RouteDescription d;
  d.num_stops = 2;
  d.stop[0] = {0, 0, 0};
  d.stop[1] = {2000, 0, 0};
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  d.limits.cruise_speed_mps = 30;
  return d;
}

// Large objects: static, as on a flight computer.
airtube::route::RoutePlan g_plan;
airtube::control::MpcController<Scalar> g_mpc;

}  // namespace

int main() {
  using airtube::control::SetupError;
  if (g_plan.build(twoStops()) != airtube::route::PlanError::kOk) {
    AIRTUBE_SAY("mpc_one_step: the route does not plan\n");
    return 1;
  }
  const airtube::model::VehicleParams<double> vehicle;  // the seed's
  airtube::control::MpcConfig config;
  config.weights = airtube::control::seedWeights();
  if (const SetupError e = g_mpc.setup(vehicle, config); e != SetupError::kOk) {
    AIRTUBE_SAY("mpc_one_step: setup: %s\n", airtube::control::toString(e));
    return 1;
  }
  if (g_mpc.prepareRoute(g_plan) != SetupError::kOk) {
    AIRTUBE_SAY("mpc_one_step: the route does not prepare\n");
    return 1;
  }
  // At rest on the ground at A, one second into the flight (the plan's climb has begun).
  const airtube::control::MpcController<Scalar>::State x =
      airtube::control::MpcController<Scalar>::State::Zero();
  const airtube::control::ControlOutput out = g_mpc.step(x, 1.0, g_plan);
#ifdef AIRTUBE_CONSUMER_PLANT_MALLOC
  static void* volatile planted = nullptr;  // kept: the compiler may not drop the allocation
  planted = std::malloc(16);
#endif
  const bool optimal = out.status == airtube::solver::SolveStatus::kOptimal;
  bool forces_ok = true;
  for (int i = 0; i < 4; ++i) {
    const double f = out.motor_force_n(i);
    forces_ok = forces_ok && std::isfinite(f) && f >= 0 && f <= vehicle.motor_force_max_n;
  }
  AIRTUBE_SAY(
      "mpc_one_step: %s after %d passes, largest KKT residual %.3g, forces %.1f %.1f %.1f "
      "%.1f N (hover %.1f N a motor)\n",
      airtube::solver::toString(out.status), out.iterations, out.kkt_max, out.motor_force_n(0),
      out.motor_force_n(1), out.motor_force_n(2), out.motor_force_n(3),
      vehicle.hoverForcePerMotorN());
  const double kkt_bound = sizeof(Scalar) == sizeof(double) ? 1e-6 : 1e-2;
  return optimal && out.kkt_max < kkt_bound && forces_ok && !out.fallback ? 0 : 1;
}
