// The seed paper's Fig. 2 check: the same inputs through the linear and the nonlinear model.
//
// Measured (10 s tilt manoeuvre, pitch to the peak and back, roll to half of it, thrust m g,
// Table 1 inertia, exact-hold linear model, RK4 at 1 ms):
//   peak    horizontal error (share of 144 m..287 m flown)   vertical error
//   10 deg   0.19 m  (0.4 %)                                   3.5 m
//   20 deg   1.5 m   (1.6 %)                                  13.9 m
//   30 deg   5.1 m   (3.5 %)                                  30.9 m
//   45 deg  16.8 m   (7.8 %)                                  67.6 m
//   60 deg  38.8 m  (13.5 %)                                 115.9 m
// The horizontal error is the small-angle error (sin vs angle, Euler kinematics): under 4 % of
// the distance while the tilt stays below 30 deg, then growing with the cube of the angle. The
// vertical error is the thrust the tilt takes from lift, m g (1 - cos): the linear model cannot
// see it, so open loop it dominates; in closed loop the controller's altitude feedback removes it.
#include <catch2/catch.hpp>

#include "airtube/sim/model_comparison.hpp"

using namespace airtube;

namespace {
sim::ComparisonSummary run(double peak_deg) {
  sim::TiltManoeuvre m;
  m.peak_pitch_deg = peak_deg;
  return sim::summarize(m, sim::compareModels(sim::Params(), m));
}
}  // namespace

TEST_CASE("Fig. 2: linear and nonlinear agree below 30 deg and part beyond", "[sim][fig2]") {
  const auto at10 = run(10.0);
  const auto at20 = run(20.0);
  const auto at30 = run(30.0);
  const auto at45 = run(45.0);
  const auto at60 = run(60.0);
  CHECK(at30.max_tilt_deg == Approx(30.0).margin(0.5));  // the manoeuvre reaches its peak

  // Horizontal: within 4 % of the distance flown up to 30 deg.
  CHECK(at10.relative_horizontal_error < 0.005);
  CHECK(at20.relative_horizontal_error < 0.02);
  CHECK(at30.relative_horizontal_error < 0.04);
  // ... and growing much faster than the angle past it (about the cube).
  CHECK(at45.relative_horizontal_error > 0.07);
  CHECK(at60.relative_horizontal_error > 0.12);
  CHECK(at60.max_horizontal_error_m > 6.0 * at30.max_horizontal_error_m);

  // Vertical: the lost lift m g (1 - cos tilt); from 30 to 60 deg it grows like
  // (1 - cos 60) / (1 - cos 30) = 3.73.
  const double ratio = at60.max_vertical_error_m / at30.max_vertical_error_m;
  CHECK(ratio == Approx(3.73).epsilon(0.05));
  CHECK(at30.max_vertical_error_m == Approx(30.9).epsilon(0.02));
}

TEST_CASE("Fig. 2: tiny manoeuvres agree to second order", "[sim][fig2]") {
  // Errors of a linearisation shrink with the square of the amplitude.
  const auto a = run(1.0);
  const auto b = run(2.0);
  CHECK(b.max_position_error_m / a.max_position_error_m == Approx(4.0).epsilon(0.02));
  CHECK(a.max_position_error_m < 0.05);
}

TEST_CASE("Fig. 2 inputs stay inside the motor limits", "[sim][fig2]") {
  sim::TiltManoeuvre m;
  m.peak_pitch_deg = 60.0;
  const auto inputs = sim::tiltManoeuvreInputs(sim::Params(), m);
  REQUIRE(inputs.size() == 100);
  for (const auto& f : inputs) {
    CHECK(f.minCoeff() > 0.0);
    CHECK(f.maxCoeff() < 9000.0);
  }
}
