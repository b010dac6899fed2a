// The motors as built: thrust scale, the exact mean of the first-order lag over a period, the
// motor range, and bad settings refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "airtube/sim/motor_spread.hpp"

using namespace airtube::sim;

TEST_CASE("motor spread: scaled thrust through a first-order lag, its mean over the period",
          "[motors]") {
  MotorSpreadConfig c;
  c.thrust_scale << 0.95, 1.0, 1.05, 1.0;
  c.lag_s << 0.0, 0.05, 0.05, 0.0;
  MotorSpread m(c, Params());
  m.reset(Forces::Constant(1000));
  const Forces out = m.apply(Forces::Constant(2000), 0.1);
  CHECK(out(0) == Approx(1900));  // no lag: the scaled command
  CHECK(out(3) == Approx(2000));
  // f(t) = 2000 - 1000 e^{-t/tau}: mean over 0.1 s is 2000 - 1000 tau/T (1 - e^{-T/tau}).
  const double mean = 2000 - 1000 * 0.05 / 0.1 * (1 - std::exp(-2.0));
  CHECK(out(1) == Approx(mean).epsilon(1e-12));
  CHECK(out(2) == Approx(1.05 * 2000 - 1000 * 0.05 / 0.1 * (1 - std::exp(-2.0)) -
                         0.05 * 2000 * 0.05 / 0.1 * (1 - std::exp(-2.0)))
                      .epsilon(1e-12));
  // Held long enough, the lagged motors reach the scaled command; never beyond the range.
  for (int i = 0; i < 50; ++i) m.apply(Forces::Constant(2000), 0.1);
  CHECK(m.apply(Forces::Constant(2000), 0.1)(2) == Approx(2100).epsilon(1e-9));
  CHECK(m.apply(Forces::Constant(9000), 5.0)(2) == 9000);
}

TEST_CASE("motor spread: settings outside the documented ranges are refused", "[motors]") {
  MotorSpreadConfig c;
  CHECK_FALSE(c.active());
  c.thrust_scale(2) = 1.6;
  CHECK_THROWS_AS(c.validate(), std::invalid_argument);
  c.thrust_scale(2) = 1.0;
  c.lag_s(0) = NAN;
  CHECK_THROWS_AS(MotorSpread(c, Params()), std::invalid_argument);
}
