// The airspeed drag (aero.hpp): its force and power, the plant's integration of it against the
// closed-form solution, its work, and the seed paper's push with it off.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "airtube/sim/aero.hpp"
#include "airtube/sim/linear_plant.hpp"
#include "airtube/sim/nonlinear_plant.hpp"

using namespace airtube::sim;

namespace {

const Forces kHover = Forces::Constant(800 * 9.81 / 4);

State aloft() {
  State x = State::Zero();
  x(2) = 500;
  return x;
}

}  // namespace

TEST_CASE("the drag is -1/2 rho CdA |v - w| (v - w), its power 1/2 rho CdA |v - w|^3", "[aero]") {
  AeroConfig aero;
  const Eigen::Vector3d v(50, 0, 0), w(-10, 5, 0);
  const Eigen::Vector3d f = dragForceN(aero, v, w);
  const Eigen::Vector3d air = v - w;
  CHECK((f + 0.5 * 1.225 * 1.5 * air.norm() * air).norm() < 1e-9);
  CHECK(f.dot(air) < 0);  // against the airspeed
  CHECK(dragPowerW(aero, v, w) == Approx(-f.dot(air)).epsilon(1e-12));
  // At the default drag area, 50 m/s in still air takes 2.3 kN (docs/flying.md's figure).
  CHECK(dragForceN(aero, v, Eigen::Vector3d::Zero()).norm() == Approx(2296.9).epsilon(1e-4));
  aero.drag_area_m2 = -1;
  CHECK_THROWS_AS(aero.validate(), std::invalid_argument);
  aero.drag_area_m2 = 1.5;
  aero.air_density_kgpm3 = NAN;
  CHECK_THROWS_AS(aero.validate(), std::invalid_argument);
}

TEST_CASE("a level hover in a wind drifts toward the wind speed as the closed form says",
          "[aero]") {
  // Level, thrust = weight, still at first: dv/dt = k (w - v)^2 with k = 1/2 rho CdA / m, so
  // v(t) = w - 1 / (1 / w + k t). The drag's work is the integral of k m (w - v)^3.
  NonlinearPlant plant(Params(), PlantConfig{});
  plant.reset(aloft());
  const double w = 10, k = 0.5 * 1.225 * 1.5 / 800;
  plant.setWind(Eigen::Vector3d(w, 0, 0));
  double t = 0;
  for (int i = 0; i < 600; ++i, t += 0.1) plant.advance(kHover, 0.1);
  const double expected = w - 1.0 / (1.0 / w + k * t);
  CHECK(plant.state()(3) == Approx(expected).epsilon(1e-6));
  CHECK(std::fabs(plant.state()(4)) < 1e-12);
  CHECK(plant.state()(2) == Approx(500).margin(1e-6));
  // Work: m k integral of (w - v)^3 dt, with w - v = 1 / (1/w + k t): m k [-(1/w + k t)^-2 /
  // (2 k)] from 0 to t = m / 2 (w^2 - (w - v)^2).
  const double relative = w - expected;
  CHECK(plant.dragEnergyJ() == Approx(800 * 0.5 * (w * w - relative * relative)).epsilon(1e-3));
}

TEST_CASE("with airspeed drag off the wind pushes with 1/2 rho CdA |w| w whatever the speed",
          "[aero]") {
  AeroConfig off;
  off.airspeed_drag = false;
  NonlinearPlant plant(Params(), PlantConfig{});
  plant.setAero(off);
  State x = aloft();
  x(3) = 50;  // fast: the paper's model has no drag on it
  plant.reset(x);
  plant.setWind(Eigen::Vector3d(0, 10, 0));
  plant.advance(kHover, 10.0);
  const double push = 0.5 * 1.225 * 1.5 * 100 / 800;
  CHECK(plant.state()(3) == Approx(50).epsilon(1e-12));
  CHECK(plant.state()(4) == Approx(push * 10).epsilon(1e-9));
  CHECK(plant.dragEnergyJ() == 0);
  CHECK_THROWS_AS(plant.setWind(Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

TEST_CASE("the linear plant has the same drag, Euler-integrated", "[aero]") {
  LinearPlant plant(Params(), 0.1);
  State x = aloft();
  x(3) = 40;
  plant.reset(x);
  plant.advance(kHover, 0.1);
  const double k = 0.5 * 1.225 * 1.5 / 800;
  CHECK(plant.state()(3) == Approx(40 - 0.1 * k * 40 * 40).epsilon(1e-12));
}
