#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "airtube/firmware/model/mixer.hpp"
#include "airtube/sim/nonlinear_plant.hpp"

using namespace airtube;
using sim::Forces;
using sim::State;

namespace {
// A smooth manoeuvre with every coupling excited: rates, tilt, climb.
State manoeuvreStart() {
  State s = State::Zero();
  s(model::kPosZ) = 200.0;
  s(model::kVelX) = 20.0;
  s(model::kRoll) = 0.3;
  s(model::kPitch) = -0.2;
  s(model::kRateP) = 0.4;
  s(model::kRateQ) = -0.3;
  s(model::kRateR) = 0.5;
  return s;
}
Forces manoeuvreForces() {
  return Forces(2300.0, 1700.0, 2100.0, 1900.0);
}

State integrate(double dt_s, double duration_s) {
  const sim::Params params;
  State s = manoeuvreStart();
  const int steps = static_cast<int>(std::lround(duration_s / dt_s));
  for (int i = 0; i < steps; ++i)
    s = sim::NonlinearPlant::rk4Step(params, s, manoeuvreForces(), dt_s);
  return s;
}
}  // namespace

TEST_CASE("RK4 converges with fourth order", "[sim][rk4]") {
  const double duration = 4.0;
  const State reference = integrate(1e-4, duration);
  double previous_error = 0.0;
  for (double dt : {0.2, 0.1, 0.05, 0.025}) {
    const double error = (integrate(dt, duration) - reference).norm();
    if (previous_error > 0.0) {
      const double order = std::log2(previous_error / error);
      INFO("dt = " << dt << " error = " << error << " observed order = " << order);
      CHECK(order > 3.7);
      CHECK(order < 4.3);
    }
    previous_error = error;
  }
}

TEST_CASE("the plant rejects bad numbers at its boundary", "[sim][plant]") {
  sim::NonlinearPlant plant(sim::Params(), sim::PlantConfig{});
  State s = manoeuvreStart();
  s(model::kVelY) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(plant.reset(s), Catch::Contains("vy_mps") && Catch::Contains("not finite"));
  plant.reset(manoeuvreStart());
  Forces f = manoeuvreForces();
  f(2) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(plant.advance(f, 0.1), Catch::Contains("motor 3"));
  f(2) = -50.0;
  CHECK_THROWS_WITH(plant.advance(f, 0.1), Catch::Contains("motor 3"));
  f(2) = 9500.0;
  CHECK_THROWS_WITH(plant.advance(f, 0.1), Catch::Contains("9500"));
  CHECK_THROWS_WITH(plant.advance(manoeuvreForces(), 0.0), Catch::Contains("duration_s"));
  CHECK_THROWS_WITH(plant.advance(manoeuvreForces(), std::nan("")), Catch::Contains("duration_s"));
  CHECK_THROWS(sim::NonlinearPlant(sim::Params(), sim::PlantConfig{0.0, true}));
  sim::Params bad;
  bad.jzz_kgm2 = -1.0;
  CHECK_THROWS_WITH(sim::NonlinearPlant(bad, sim::PlantConfig{}), Catch::Contains("parameters"));
  // A rejected call leaves the state untouched.
  CHECK(plant.state() == manoeuvreStart());
}

TEST_CASE("ground contact: the vehicle rests and cannot sink", "[sim][plant]") {
  const sim::Params params;
  sim::NonlinearPlant plant(params, sim::PlantConfig{});
  sim::AeroConfig no_drag;  // the closed-form lift-off below has no drag in it
  no_drag.airspeed_drag = false;
  plant.setAero(no_drag);
  plant.reset(State::Zero());
  CHECK(plant.onGround());
  // Below-hover thrust on the ground: stays put.
  for (int i = 0; i < 20; ++i) plant.advance(Forces::Constant(1000.0), 0.1);
  CHECK(plant.state().cwiseAbs().maxCoeff() == 0.0);
  CHECK(plant.onGround());
  // Lift-off with 10 % excess thrust: a = 0.1 g.
  plant.advance(model::hoverForces(params) * 1.1, 1.0);
  CHECK_FALSE(plant.onGround());
  CHECK(plant.state()(model::kPosZ) == Approx(0.5 * 0.981).epsilon(1e-6));
  // Rotors off: free fall back, then rest on the ground, never below it.
  double lowest = 1e9;
  for (int i = 0; i < 30; ++i) {
    plant.advance(Forces::Zero(), 0.1);
    lowest = std::min(lowest, plant.state()(model::kPosZ));
  }
  CHECK(lowest == 0.0);
  CHECK(plant.onGround());
  CHECK(plant.state().segment<3>(model::kVelX).norm() == 0.0);
  CHECK(plant.timeS() == Approx(6.0));
}

TEST_CASE("sub-steps: a period that is not a multiple of the sub-step", "[sim][plant]") {
  const sim::Params params;
  sim::NonlinearPlant coarse(params, sim::PlantConfig{0.03, false});
  sim::NonlinearPlant fine(params, sim::PlantConfig{1e-4, false});
  coarse.reset(manoeuvreStart());
  fine.reset(manoeuvreStart());
  coarse.advance(manoeuvreForces(), 0.1);
  fine.advance(manoeuvreForces(), 0.1);
  CHECK((coarse.state() - fine.state()).norm() < 1e-6);
}
