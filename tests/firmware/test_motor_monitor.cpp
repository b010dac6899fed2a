// A motor lost: the monitor that finds it (the residual against a prediction, the ESC
// telemetry), the allocation without it, and the core that flies the descent without it.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "airtube/firmware/app/dead_reckoning.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/app/motor_monitor.hpp"
#include "airtube/firmware/control/descent_controller.hpp"
#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/model/state_layout.hpp"

using namespace airtube;

namespace {

const model::VehicleParams<double> kParams;
const double kHoverN = kParams.hoverForcePerMotorN();

/// The linear model one period on: what the monitor compares a measured state against.
Eigen::Matrix<double, 12, 1> stepModel(const Eigen::Matrix<double, 12, 1>& x,
                                       const Eigen::Vector4d& u) {
  static const model::DiscreteLinearModel<double> m = model::discretize(
      model::continuousLinearModel(kParams), 0.1, model::Discretization::kForwardEuler);
  return m.a * x + m.b * u + m.c;
}

app::MotorMonitor monitor() {
  app::MotorMonitor mon;
  mon.configure(kParams, app::MotorMonitorConfig{}, 0.1);
  return mon;
}

}  // namespace

TEST_CASE("the residual finds the motor that gives nothing, in two steps", "[motor-loss]") {
  for (int lost = 0; lost < 4; ++lost) {
    app::MotorMonitor mon = monitor();
    Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
    x(model::kPosZ) = 100;
    const Eigen::Vector4d commanded = Eigen::Vector4d::Constant(kHoverN);
    Eigen::Vector4d delivered = commanded;
    delivered(lost) = 0;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Matrix<double, 12, 1> predicted = stepModel(x, commanded);
      x = stepModel(x, delivered);
      mon.onResidual(x, predicted, commanded);
      if (k == 0) {
        CHECK(mon.suspect() == lost);
        CHECK(mon.lost() == app::MotorMonitor::kNone);  // one step is a suspicion only
      }
    }
    CHECK(mon.lost() == lost);
    // Once lost, it stays the one lost: another motor short afterwards is not blamed instead.
    const int other = (lost + 1) % 4;
    Eigen::Vector4d other_short = commanded;
    other_short(other) = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix<double, 12, 1> predicted = stepModel(x, commanded);
      x = stepModel(x, other_short);
      mon.onResidual(x, predicted, commanded);
    }
    CHECK(mon.lost() == lost);
  }
}

TEST_CASE("the residual does not blame a motor for what it did not do", "[motor-loss]") {
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  x(model::kPosZ) = 100;
  const Eigen::Vector4d commanded = Eigen::Vector4d::Constant(kHoverN);
  SECTION("the opposite motor giving more: the same torque, but more thrust, not less") {
    app::MotorMonitor mon = monitor();
    Eigen::Vector4d delivered = commanded;
    delivered(2) += kHoverN;
    for (int k = 0; k < 5; ++k) {
      const Eigen::Matrix<double, 12, 1> predicted = stepModel(x, commanded);
      x = stepModel(x, delivered);
      mon.onResidual(x, predicted, commanded);
    }
    CHECK(mon.lost() == app::MotorMonitor::kNone);
  }
  SECTION("every motor short by a third (a heavy vehicle): thrust short, but no torque") {
    app::MotorMonitor mon = monitor();
    for (int k = 0; k < 5; ++k) {
      const Eigen::Matrix<double, 12, 1> predicted = stepModel(x, commanded);
      x = stepModel(x, commanded * (2.0 / 3.0));
      mon.onResidual(x, predicted, commanded);
    }
    CHECK(mon.lost() == app::MotorMonitor::kNone);
  }
  SECTION("a short torque deficit (a gust) that ends: a suspicion that is dropped") {
    app::MotorMonitor mon = monitor();
    Eigen::Vector4d delivered = commanded;
    delivered(0) = 0;
    Eigen::Matrix<double, 12, 1> predicted = stepModel(x, commanded);
    x = stepModel(x, delivered);
    mon.onResidual(x, predicted, commanded);
    REQUIRE(mon.suspect() == 0);
    predicted = stepModel(x, commanded);
    x = stepModel(x, commanded);
    mon.onResidual(x, predicted, commanded);
    CHECK(mon.suspect() == app::MotorMonitor::kNone);
    CHECK(mon.lost() == app::MotorMonitor::kNone);
  }
}

TEST_CASE("the telemetry names a stopped motor at once; a lost motor stays lost", "[motor-loss]") {
  app::MotorMonitor mon = monitor();
  const Eigen::Vector4d commanded = Eigen::Vector4d::Constant(kHoverN);
  app::MotorTelemetry t;
  for (int i = 0; i < 4; ++i) {
    t.erpm[i] = 2800;
    t.current_a[i] = 12;
  }
  mon.onTelemetry(t, commanded);
  CHECK(mon.lost() == app::MotorMonitor::kNone);
  t.erpm[3] = 2400;  // a slower motor is no stopped one
  mon.onTelemetry(t, commanded);
  CHECK(mon.lost() == app::MotorMonitor::kNone);
  SECTION("speed") {
    t.erpm[1] = 0;
  }
  SECTION("current: a propeller lost, its motor spinning free") {
    t.current_a[1] = 0.5;
  }
  mon.onTelemetry(t, commanded);
  CHECK(mon.lost() == 1);
  t.erpm[1] = 2800;
  t.current_a[1] = 12;
  mon.onTelemetry(t, commanded);
  CHECK(mon.lost() == 1);
}

TEST_CASE("without a motor: hover on the other diagonal, and the one axis it can turn",
          "[motor-loss]") {
  const Eigen::Matrix4d mixer = model::mixerMatrix(kParams);
  for (int lost = 0; lost < 4; ++lost) {
    const int opposite = control::oppositeMotor(lost);
    // Hover: the opposite motor stops too, the other two carry half the weight each.
    const Eigen::Vector4d hover(kParams.mass_kg * kParams.gravity_mps2, 0, 0, 0);
    const Eigen::Vector4d f = control::forcesWithoutMotor(kParams, hover, lost);
    CHECK(f(lost) == 0.0);
    CHECK(std::fabs(f(opposite)) < 1e-6);
    for (int i = 0; i < 4; ++i) {
      if (i != lost && i != opposite) CHECK(f(i) == Approx(2 * kHoverN));
    }
    // A torque the three can make: thrust, roll and pitch exactly.
    Eigen::Vector4d wrench = hover;
    wrench(1) = 0.3 * kParams.moment_arm_m * kHoverN * (mixer(1, opposite) > 0 ? 1 : -1);
    wrench(2) = 0.3 * kParams.moment_arm_m * kHoverN * (mixer(2, opposite) > 0 ? 1 : -1);
    Eigen::Vector4d g = control::forcesWithoutMotor(kParams, wrench, lost);
    CHECK(g(lost) == 0.0);
    CHECK(g(opposite) > 0);
    CHECK((mixer * g).head<3>().isApprox(wrench.head<3>(), 1e-9));
    // The other way the opposite motor would have to pull: it stops, and the pair gives the
    // thrust and the torque's part about the axis across its diagonal.
    wrench(1) = -wrench(1);
    wrench(2) = -wrench(2);
    g = control::forcesWithoutMotor(kParams, wrench, lost);
    CHECK(g(lost) == 0.0);
    CHECK(g(opposite) == 0.0);
    CHECK((mixer * g)(0) == Approx(wrench(0)));
  }
}

TEST_CASE("the core finds a lost motor in flight and flies the descent without it",
          "[motor-loss][core]") {
  static app::FlightCore<double> core;
  route::RouteDescription d;
  d.num_stops = 2;
  d.limits.cruise_altitude_m = 60;
  d.limits.cruise_speed_mps = 20;
  d.stop[1] = {3000, 0, 0};
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  control::MpcConfig mpc;
  mpc.tube_radius_m = 10;
  app::CoreConfig config;
  config.nav.gate_position_m = 1e9;  // the linear plant below jumps as no navigation unit would
  config.nav.gate_velocity_mps = 1e9;
  config.nav.gate_angle_rad = 1e9;
  core.powerOnReset();
  core.configure(config);
  REQUIRE(core.loadRoute(d, mpc, 2.0) == app::RouteLoad::kOk);
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  const std::int64_t k_stop = 600;  // 60 s: in the cruise
  std::int64_t k_found = -1;
  app::CoreCommand c;
  for (std::int64_t k = 0; k < 700; ++k) {
    app::StateSample s;
    s.utime_us = k * app::kControlPeriodUs;
    s.boot_id = 1;
    for (int i = 0; i < 12; ++i) s.x[i] = x(i);
    REQUIRE(core.onState(s, static_cast<std::uint64_t>(s.utime_us), c));
    if (k < k_stop) REQUIRE(c.motor_lost == -1);  // no false alarm in the climb and the cruise
    if (c.motor_lost >= 0 && k_found < 0) k_found = k;
    Eigen::Vector4d u = c.force_n;
    if (k >= k_stop) u(1) = 0;  // motor 2 gives nothing from 60 s on
    x = stepModel(x, u);
  }
  REQUIRE(k_found > 0);
  CHECK(k_found - k_stop <= 2);  // within 0.2 s, from the residual alone (no telemetry here)
  CHECK(c.motor_lost == 1);
  CHECK(c.rung == app::Rung::kDescent);
  CHECK(c.force_n(1) == 0.0);
  CHECK(core.counters().motor_losses == 1);
  // It came down from the 60 m cruise in the 10 s since: the quick descent (the linear plant has
  // no ground to stop it).
  CHECK(x(model::kPosZ) < 10.0);
}

TEST_CASE("the descent sinks at its rate above the slow height and slows below it",
          "[control][descent]") {
  const model::VehicleParams<double> params;
  const control::DescentConfig config;
  const double weight_n = params.mass_kg * params.gravity_mps2;
  // Level, at rest across, sinking at the rate the law wants there: no vertical push, so the
  // four forces together hold the weight.
  for (const double z : {config.slow_height_m + 15.0, config.slow_height_m - 3.0}) {
    const double wanted = z > config.slow_height_m ? config.descent_rate_mps : config.slow_rate_mps;
    Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
    x(model::kPosZ) = z;
    x(model::kVelZ) = -wanted;
    INFO("height " << z << " m, sinking at " << wanted << " m/s");
    CHECK(control::descentForces(params, config, x).sum() == Approx(weight_n).margin(1.0));
  }
  // Below the slow height, sinking at the fast rate: the law brakes (more than the weight).
  Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
  x(model::kPosZ) = config.slow_height_m - 3.0;
  x(model::kVelZ) = -config.descent_rate_mps;
  CHECK(control::descentForces(params, config, x).sum() > weight_n + 100);
}

TEST_CASE("with a motor lost the descent sinks on its braking profile: fast only high up",
          "[control][descent][motor]") {
  const model::VehicleParams<double> params;
  const control::DescentConfig config;
  const double weight_n = params.mass_kg * params.gravity_mps2;
  // Level, at rest across, sinking at the profile's speed for its height (slow + sqrt(2 a z),
  // at most the motor-loss rate): no vertical push, so the three motors left hold the weight.
  for (const double z : {1.0, 4.0, 30.0, 200.0}) {
    const double profile_mps =
        std::fmin(config.motor_loss_rate_mps,
                  config.slow_rate_mps + std::sqrt(2 * config.motor_loss_brake_mps2 * z));
    Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
    x(model::kPosZ) = z;
    x(model::kVelZ) = -profile_mps;
    INFO("height " << z << " m, sinking at " << profile_mps << " m/s");
    const Eigen::Vector4d f = control::descentForces(params, config, x, /*lost_motor=*/0);
    CHECK(f(0) == 0.0);
    CHECK(f.sum() == Approx(weight_n).margin(1.0));
  }
}

TEST_CASE("the descent's tilt toward stopping a drift is bounded on both sides",
          "[control][descent]") {
  const model::VehicleParams<double> params;
  const control::DescentConfig config;
  const Eigen::Matrix4d mixer = model::mixerMatrix(params);
  // Level and without rates, drifting fast along x or y: the law wants more tilt than its bound,
  // so the torque it asks is the attitude stiffness times the bound, whichever way it leans.
  const double bound_torque_roll_nm = params.jxx_kgm2 * config.k_angle_per_s2 * config.max_tilt_rad;
  const double bound_torque_pitch_nm =
      params.jyy_kgm2 * config.k_angle_per_s2 * config.max_tilt_rad;
  for (const double drift_mps : {-40.0, 40.0}) {
    for (const int axis : {model::kVelX, model::kVelY}) {
      Eigen::Matrix<double, 12, 1> x = Eigen::Matrix<double, 12, 1>::Zero();
      x(model::kPosZ) = 50;
      x(model::kVelZ) = -config.descent_rate_mps;
      x(axis) = drift_mps;
      INFO("drift " << drift_mps << " m/s along state " << axis);
      const Eigen::Vector4d wrench = mixer * control::descentForces(params, config, x);
      const int torque_row = axis == model::kVelX ? 2 : 1;
      const double bound_nm = axis == model::kVelX ? bound_torque_pitch_nm : bound_torque_roll_nm;
      CHECK(std::fabs(wrench(torque_row)) == Approx(bound_nm).epsilon(1e-6));
      CHECK(std::fabs(wrench(3 - torque_row)) < 1e-6 * bound_nm);  // the other axis left alone
    }
  }
}

TEST_CASE("dead reckoning moves to the last period boundary at or before the time asked",
          "[app][dead-reckoning]") {
  const model::VehicleParams<double> params;
  const model::DiscreteLinearModel<double> m = model::discretize(
      model::continuousLinearModel(params), 0.1, model::Discretization::kZeroOrderHold);
  app::DeadReckoning dr;
  dr.setup(params, 0.1);
  Eigen::Matrix<double, 12, 1> x0 = Eigen::Matrix<double, 12, 1>::Zero();
  x0(model::kPosZ) = 40;
  x0(model::kVelX) = 10;
  const Eigen::Vector4d climb_n = Eigen::Vector4d::Constant(2100);  // above hover: it climbs
  dr.anchor(x0, 5.0, climb_n);
  const Eigen::Matrix<double, 12, 1> x1 = m.a * x0 + m.b * climb_n + m.c;
  const Eigen::Matrix<double, 12, 1> x2 = m.a * x1 + m.b * climb_n + m.c;
  // Before the next boundary (within the half period a time computed in double may miss it by):
  // the anchor itself; on it and up to just before the one after: one period; then two.
  CHECK(dr.predictAt(5.04) == x0);
  CHECK(dr.predictAt(5.1) == x1);
  CHECK(dr.predictAt(5.14) == x1);
  CHECK(dr.predictAt(5.2) == x2);
  CHECK(dr.predictAt(5.1) == x2);  // never back
  // A gap longer than one call may cover is taken as that long: the reckoning stops there and
  // goes on from it at the next call.
  app::DeadReckoning capped;
  capped.setup(params, 0.1);
  capped.anchor(x0, 0.0, climb_n);
  Eigen::Matrix<double, 12, 1> x_cap = x0;
  for (int i = 0; i < app::DeadReckoning::kMaxPeriodsPerCall; ++i) {
    x_cap = m.a * x_cap + m.b * climb_n + m.c;
  }
  CHECK(capped.predictAt(1e6) == x_cap);
}
