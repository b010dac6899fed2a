// The flight computer's navigation filter: latency compensation against the model it uses, the
// jump gate, and the re-sync that keeps it from locking out.
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/app/nav_filter.hpp"
#include "airtube/firmware/model/mixer.hpp"

using namespace airtube;
using State = app::NavFilter::State;

TEST_CASE("nav filter: a solution 50 ms old is moved on with the model and the last command",
          "[nav]") {
  const model::VehicleParams<double> params;
  app::NavFilter filter;
  app::NavFilterConfig config;
  config.latency_s = 0.05;
  REQUIRE(filter.setup(params, config));
  State x = State::Zero();
  x(2) = 100;
  x(3) = 40;    // 40 m/s east
  x(7) = 0.1;   // pitched: accelerating east at about g * 0.1
  x(10) = 0.2;  // pitching up
  const Eigen::Vector4d hover = model::hoverForces(params);
  const Eigen::Vector3d extra(-1.5, 0, 0);  // drag and disturbance, m/s^2
  const State y = filter.compensate(x, hover, extra);
  // The exact hold of the chain of integrators: pitch moves by q L, velocity by g (pitch L +
  // q L^2 / 2) + extra L, position by the integral of that.
  const double l = 0.05, g = 9.81;
  CHECK(y(7) == Approx(0.1 + 0.2 * l).epsilon(1e-12));
  CHECK(y(3) == Approx(40 + g * (0.1 * l + 0.2 * l * l / 2) - 1.5 * l).epsilon(1e-12));
  CHECK(
      y(0) ==
      Approx(40 * l + g * (0.1 * l * l / 2 + 0.2 * l * l * l / 6) - 1.5 * l * l / 2).epsilon(1e-9));
  CHECK(y(2) == Approx(100).margin(1e-9));  // hover thrust: no vertical change
  // No latency: the solution as it is.
  config.latency_s = 0;
  REQUIRE(filter.setup(params, config));
  CHECK(filter.compensate(x, hover, extra) == x);
  config.latency_s = 0.2;  // longer than a period: refused
  CHECK_FALSE(filter.setup(params, config));
  config.latency_s = -0.01;
  CHECK_FALSE(filter.setup(params, config));
}

TEST_CASE("nav filter: a jump is replaced by the prediction, a lasting one re-synced", "[nav]") {
  const model::VehicleParams<double> params;
  app::NavFilter filter;
  app::NavFilterConfig config;
  config.max_rejects = 5;
  REQUIRE(filter.setup(params, config));
  State predicted = State::Zero();
  predicted(2) = 100;
  State near = predicted;
  near(0) += 3;  // within the 10 m gate
  CHECK(filter.gate(near, &predicted) == near);
  State jumped = predicted;
  jumped(0) += 30;
  CHECK(filter.gate(jumped, &predicted) == predicted);
  CHECK(filter.counters().rejected == 1);
  State spun = predicted;
  spun(6) += 0.3;  // roll 17 deg off the prediction
  CHECK(filter.gate(spun, &predicted) == predicted);
  State fast = predicted;
  fast(4) -= 6;
  CHECK(filter.gate(fast, &predicted) == predicted);
  CHECK(filter.counters().rejected == 3);
  // No prediction: taken as it is (nothing to compare with), and the run of rejections ends.
  CHECK(filter.gate(jumped, nullptr) == jumped);
  for (int i = 0; i < 5; ++i) CHECK(filter.gate(jumped, &predicted) == predicted);
  // The sixth in a row is taken: the filter cannot know which one is wrong.
  CHECK(filter.gate(jumped, &predicted) == jumped);
  CHECK(filter.counters().rejected == 8);
  CHECK(filter.counters().resyncs == 1);
  config.gate_position_m = 0;
  CHECK_FALSE(filter.setup(params, config));
}

TEST_CASE("nav filter: the gate holds on every axis of position, velocity and attitude", "[nav]") {
  const model::VehicleParams<double> params;
  app::NavFilter filter;
  app::NavFilterConfig config;
  config.max_rejects = 1000;
  REQUIRE(filter.setup(params, config));
  State predicted = State::Zero();
  predicted(2) = 100;
  // One axis at a time, each just past its gate: refused, the prediction flown instead.
  const struct {
    int index;
    double past_gate;
  } axes[] = {{0, 1.01 * config.gate_position_m},   {1, 1.01 * config.gate_position_m},
              {2, 1.01 * config.gate_position_m},   {3, 1.01 * config.gate_velocity_mps},
              {4, 1.01 * config.gate_velocity_mps}, {5, 1.01 * config.gate_velocity_mps},
              {6, 1.01 * config.gate_angle_rad},    {7, 1.01 * config.gate_angle_rad}};
  int refused = 0;
  for (const auto& a : axes) {
    State off = predicted;
    off(a.index) += a.past_gate;
    INFO("state component " << a.index);
    CHECK(filter.gate(off, &predicted) == predicted);
    CHECK(filter.counters().rejected == static_cast<std::uint32_t>(++refused));
  }
}

TEST_CASE("nav filter: each setting out of its range is refused, and the core will not load then",
          "[nav]") {
  const model::VehicleParams<double> params;
  app::NavFilter filter;
  REQUIRE(filter.setup(params, app::NavFilterConfig{}));
  const auto spoiled = [](auto spoil) {
    app::NavFilterConfig c;
    spoil(c);
    return c;
  };
  const app::NavFilterConfig bad[] = {
      spoiled([](auto& c) { c.latency_s = std::nan(""); }),
      spoiled([](auto& c) { c.latency_s = -0.01; }),
      spoiled([](auto& c) { c.latency_s = 0.11; }),
      spoiled([](auto& c) { c.gate_position_m = 0; }),
      spoiled([](auto& c) { c.gate_velocity_mps = 0; }),
      spoiled([](auto& c) { c.gate_angle_rad = -1; }),
      spoiled([](auto& c) { c.max_rejects = -1; }),
  };
  for (const app::NavFilterConfig& c : bad) CHECK_FALSE(filter.setup(params, c));
  // The flight core asks the filter first: a route is refused with the reason, not flown.
  static app::FlightCore<double> core;
  core.powerOnReset();
  app::CoreConfig core_config;
  core_config.nav.gate_angle_rad = 0;
  core.configure(core_config);
  route::RouteDescription d;
  d.num_stops = 2;
  d.stop[1].x = 1000;
  CHECK(core.loadRoute(d, control::MpcConfig{}, 2.0) == app::RouteLoad::kNavConfig);
}
