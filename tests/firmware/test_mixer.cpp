#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>

#include "airtube/firmware/model/mixer.hpp"

using namespace airtube::model;

TEMPLATE_TEST_CASE("mixer times its inverse is the identity", "[model][mixer]", float, double) {
  const auto params = VehicleParams<TestType>();
  const Matrix4<TestType> product = mixerMatrix(params) * inverseMixerMatrix(params);
  const TestType tol = std::is_same<TestType, float>::value ? TestType(1e-5) : TestType(1e-12);
  CHECK((product - Matrix4<TestType>::Identity()).cwiseAbs().maxCoeff() < tol);
  const Matrix4<TestType> reverse = inverseMixerMatrix(params) * mixerMatrix(params);
  CHECK((reverse - Matrix4<TestType>::Identity()).cwiseAbs().maxCoeff() < tol);
}

TEST_CASE("mixer matches the paper's matrix", "[model][mixer]") {
  const VehicleParams<double> p;
  const double l = 3.0 / std::sqrt(2.0);
  CHECK(p.moment_arm_m == Approx(l));
  const Matrix4<double> m = mixerMatrix(p);
  CHECK(m.row(0) == Eigen::RowVector4d(1, 1, 1, 1));
  CHECK(m(1, 0) == Approx(l));
  CHECK(m(1, 1) == Approx(-l));
  CHECK(m(2, 0) == Approx(-l));
  CHECK(m(2, 3) == Approx(l));
  CHECK(m(3, 0) == Approx(0.01));
  CHECK(m(3, 1) == Approx(-0.01));
}

TEST_CASE("hover trim is m g / 4 per motor and produces no torque", "[model][mixer]") {
  const VehicleParams<double> p;
  CHECK(p.hoverForcePerMotorN() == Approx(800.0 * 9.81 / 4.0));
  const Eigen::Vector4d wrench = forcesToWrench(p, hoverForces(p));
  CHECK(wrench(0) == Approx(800.0 * 9.81));
  CHECK(wrench.tail<3>().cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("a pure torque is produced by differential forces", "[model][mixer]") {
  const VehicleParams<double> p;
  const Eigen::Vector4d wrench(7848.0, 500.0, -300.0, 20.0);
  const Eigen::Vector4d forces = wrenchToForces(p, wrench);
  CHECK(forces.sum() == Approx(7848.0));
  CHECK((forcesToWrench(p, forces) - wrench).norm() < 1e-9);
}

TEST_CASE("parameter sets: Table 1 default and motor point masses", "[model][params]") {
  const auto table1 = VehicleParams<double>::withInertia(InertiaSet::kTable1);
  const auto points = VehicleParams<double>::withInertia(InertiaSet::kMotorPointMasses);
  CHECK(table1.jxx_kgm2 == 1.44e4);
  CHECK(table1.jzz_kgm2 == 2.88e4);
  // The paper's formula J_xx = sum m (s2^2 + s3^2) with m = 50 kg per motor, arms at 45 deg.
  const double s = 3.0 / std::sqrt(2.0);
  CHECK(points.jxx_kgm2 == Approx(4 * 50.0 * s * s));
  CHECK(points.jzz_kgm2 == Approx(4 * 50.0 * (s * s + s * s)));
  // Table 1 is the same formula with the whole 800 kg at each motor.
  CHECK(table1.jxx_kgm2 == Approx(4 * 800.0 * s * s));
  CHECK(table1.isValid());
  CHECK(points.isValid());
  auto bad = table1;
  bad.mass_kg = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(bad.isValid());
  bad = table1;
  bad.motor_force_max_n = 1000.0;  // four motors cannot lift 800 kg
  CHECK_FALSE(bad.isValid());
}

// The figures of docs/motor-loss.md: with one motor gone, the only thrusts that hold the vehicle
// level with no roll or pitch torque also stop the opposite motor and share the weight between
// the other two, which leaves a yaw torque nothing can balance (Mueller and D'Andrea's case).
TEST_CASE("a lost motor: level hover needs the opposite one off, and leaves an unbalanced yaw",
          "[model][mixer][motor-loss]") {
  const VehicleParams<double> p;
  const double weight_n = p.mass_kg * p.gravity_mps2;
  const Matrix4<double> m = mixerMatrix(p);
  for (int lost = 0; lost < 4; ++lost) {
    // Thrust = weight, roll = pitch = 0, the lost motor's force = 0: four equations, one answer.
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a.topRows<3>() = m.topRows<3>();
    a(3, lost) = 1;
    const Eigen::Vector4d f = a.fullPivLu().solve(Eigen::Vector4d(weight_n, 0, 0, 0));
    int opposite = -1;
    for (int i = 0; i < 4; ++i) {
      if (i != lost && std::abs(f(i)) < 1e-6) opposite = i;
    }
    REQUIRE(opposite >= 0);  // the diagonal partner must stop too
    CHECK((m.col(lost) + m.col(opposite)).segment<2>(1).norm() < 1e-9);  // it is the diagonal
    for (int i = 0; i < 4; ++i) {
      if (i == lost || i == opposite) continue;
      CHECK(f(i) == Approx(weight_n / 2));  // 3,924 N each
      CHECK(f(i) <= p.motor_force_max_n);   // within the motors' 9,000 N
    }
    const double yaw_torque_nm = (m * f)(3);
    CHECK(std::abs(yaw_torque_nm) == Approx(p.yaw_torque_per_thrust_m * weight_n));  // 78.5 N m
    const double yaw_accel_radps2 = yaw_torque_nm / p.jzz_kgm2;
    CHECK(std::abs(yaw_accel_radps2) == Approx(2.725e-3).epsilon(1e-3));
  }
  // The spin that a spinning reduced-attitude flight needs builds this slowly: about 6 min from
  // rest to 1 rad/s with Table 1's inertia, 23 s with the point masses'.
  const double accel_table1 = p.yaw_torque_per_thrust_m * weight_n / p.jzz_kgm2;
  CHECK(1.0 / accel_table1 == Approx(367).epsilon(2e-3));
  const auto point = VehicleParams<double>::withInertia(InertiaSet::kMotorPointMasses);
  CHECK(1.0 / (point.yaw_torque_per_thrust_m * weight_n / point.jzz_kgm2) ==
        Approx(22.9).epsilon(2e-3));
}
