// Wind and gusts: statistics of the Gauss-Markov gusts, determinism by seed, the force, and the
// plant's external force.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "airtube/sim/nonlinear_plant.hpp"
#include "airtube/sim/wind.hpp"

using namespace airtube::sim;

TEST_CASE("gusts have the configured standard deviation and correlation time", "[wind]") {
  WindConfig c;
  c.mean_east_mps = 5;
  c.gust_std_mps = 2;
  c.gust_tau_s = 2;
  Wind wind(c);
  const int n = 200000;
  const double dt = 0.1;
  const int lag = 20;  // one correlation time
  double sum = 0, sum_sq = 0, cross = 0;
  std::vector<double> east(n);
  for (int i = 0; i < n; ++i) east[i] = wind.next(dt)(0) - 5;
  for (int i = 0; i < n; ++i) {
    sum += east[i];
    sum_sq += east[i] * east[i];
    if (i + lag < n) cross += east[i] * east[i + lag];
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  CHECK(std::fabs(mean) < 0.1);
  CHECK(std::sqrt(var) == Approx(2.0).epsilon(0.05));
  CHECK(cross / (n - lag) / var == Approx(std::exp(-1.0)).epsilon(0.08));
}

TEST_CASE("the same seed gives the same wind", "[wind]") {
  WindConfig c;
  c.gust_std_mps = 3;
  c.seed = 42;
  Wind a(c), b(c);
  for (int i = 0; i < 100; ++i) REQUIRE((a.next(0.1) - b.next(0.1)).norm() == 0.0);
  c.gust_tau_s = 0;
  CHECK_THROWS_AS(Wind(c), std::invalid_argument);
}

TEST_CASE("an external force accelerates the plant by F / m", "[wind]") {
  NonlinearPlant plant(Params(), PlantConfig{});
  AeroConfig no_drag;  // the external force alone
  no_drag.airspeed_drag = false;
  plant.setAero(no_drag);
  State x = State::Zero();
  x(2) = 100;
  plant.reset(x);
  plant.setExternalForce(Eigen::Vector3d(800, 0, 0));  // 1 m/s^2 east
  const Forces hover = Forces::Constant(800 * 9.81 / 4);
  plant.advance(hover, 2.0);
  CHECK(plant.state()(3) == Approx(2.0).epsilon(1e-9));
  CHECK(plant.state()(0) == Approx(2.0).epsilon(1e-9));  // 1/2 a t^2
  CHECK(plant.state()(2) == Approx(100).margin(1e-9));
}
