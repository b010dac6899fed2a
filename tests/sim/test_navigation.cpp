// The navigation unit's error model: the documented grades' bias and noise levels, their
// correlation time, the altimeter near the ground, and truth as truth.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "airtube/sim/navigation.hpp"

using namespace airtube::sim;

TEST_CASE("navigation grades: the documented levels, by name", "[nav]") {
  CHECK(navGradeFromName("gnss-ins") == NavGrade::kGnssIns);
  CHECK(navGradeFromName("rtk") == NavGrade::kRtk);
  CHECK(navGradeFromName("truth") == NavGrade::kTruth);
  CHECK_THROWS_AS(navGradeFromName("gps"), std::invalid_argument);
  CHECK(navErrorLevels(NavGrade::kGnssIns).latency_s == 0.05);
  CHECK(navErrorLevels(NavGrade::kRtk).latency_s == 0.02);
  CHECK(navErrorLevels(NavGrade::kRtk).position_bias_v_m <
        navErrorLevels(NavGrade::kGnssIns).position_bias_h_m / 10);
  NavigationUnit truth(NavGrade::kTruth, 1);
  State x = State::Random();
  CHECK(truth.measure(x, 0.1) == x);
}

TEST_CASE("navigation errors: bias and noise have the grade's standard deviations", "[nav]") {
  // Many short independent runs (each starts from the stationary bias distribution): the error
  // of the first sample has variance bias^2 + noise^2 on each axis.
  const NavErrorLevels l = navErrorLevels(NavGrade::kGnssIns);
  const int runs = 4000;
  double sum_east = 0, sq_east = 0, sq_up = 0;
  State aloft = State::Zero();
  aloft(2) = 100;  // above the altimeter's band: the whole vertical bias
  for (int r = 0; r < runs; ++r) {
    NavigationUnit unit(NavGrade::kGnssIns, 1000 + r);
    const State e = unit.measure(aloft, 0.1) - aloft;
    sum_east += e(0);
    sq_east += e(0) * e(0);
    sq_up += e(2) * e(2);
  }
  const double mean = sum_east / runs;
  CHECK(std::fabs(mean) < 0.05);
  const double expected_east = std::sqrt(l.position_bias_h_m * l.position_bias_h_m +
                                         l.position_noise_m * l.position_noise_m);
  const double expected_up = std::sqrt(l.position_bias_v_m * l.position_bias_v_m +
                                       l.position_noise_m * l.position_noise_m);
  CHECK(std::sqrt(sq_east / runs) == Approx(expected_east).epsilon(0.05));
  CHECK(std::sqrt(sq_up / runs) == Approx(expected_up).epsilon(0.05));
}

TEST_CASE(
    "navigation errors: the bias varies slowly, the altimeter holds the height near the "
    "ground",
    "[nav]") {
  const NavErrorLevels l = navErrorLevels(NavGrade::kGnssIns);
  NavigationUnit unit(NavGrade::kGnssIns, 5);
  State aloft = State::Zero();
  aloft(2) = 100;
  // Over 1 s the bias hardly moves (tau 120 s): consecutive errors differ by the noise only.
  const State e0 = unit.measure(aloft, 0.1) - aloft;
  const State e1 = unit.measure(aloft, 0.1) - aloft;
  CHECK(std::fabs(e1(0) - e0(0)) < 6 * l.position_noise_m);
  // On the ground the vertical error is the noise alone.
  double worst = 0;
  for (int i = 0; i < 1000; ++i) {
    worst = std::max(worst, std::fabs(unit.measure(State::Zero(), 0.1)(2)));
  }
  CHECK(worst < 5 * l.position_noise_m);
}
