#include <catch2/catch.hpp>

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
