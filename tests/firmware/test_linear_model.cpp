#include <catch2/catch.hpp>
#include <limits>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/matrix_exponential.hpp"
#include "airtube/firmware/model/mixer.hpp"

using namespace airtube::model;

TEMPLATE_TEST_CASE("continuous model has the paper's entries", "[model][linear]", float, double) {
  using S = TestType;
  const VehicleParams<S> p;
  const auto m = continuousLinearModel(p);
  CHECK(m.a(kPosX, kVelX) == 1);
  CHECK(m.a(kPosZ, kVelZ) == 1);
  CHECK(m.a(kVelX, kPitch) == Approx(9.81));
  CHECK(m.a(kVelY, kRoll) == Approx(-9.81));
  CHECK(m.a(kYaw, kRateR) == 1);
  CHECK(m.a.cwiseAbs().sum() == Approx(3 + 3 + 2 * 9.81));  // nothing else
  CHECK(m.b(kVelZ, 0) == Approx(1.0 / 800.0));
  const S l = p.moment_arm_m;
  CHECK(m.b(kRateP, 0) == Approx(l / 1.44e4));
  CHECK(m.b(kRateQ, 0) == Approx(-l / 1.44e4));
  CHECK(m.b(kRateR, 1) == Approx(-0.01 / 2.88e4));
  CHECK(m.gravity(kVelZ) == Approx(-9.81));
  // Hover trim is an equilibrium of the affine model.
  const StateVector<S> dz = m.b * hoverForces(p) + m.gravity;
  CHECK(dz.cwiseAbs().maxCoeff() < S(1e-5));
}

TEMPLATE_TEST_CASE("forward Euler is z + Ts dz", "[model][linear]", float, double) {
  using S = TestType;
  const VehicleParams<S> p;
  const auto c = continuousLinearModel(p);
  const auto d = discretize(c, S(0.1), Discretization::kForwardEuler);
  CHECK(d.dt_s == S(0.1));
  CHECK((d.a - (StateMatrix<S>::Identity() + S(0.1) * c.a)).cwiseAbs().maxCoeff() == 0);
  // Within one rounding of the product: targets with fused multiply-add (aarch64, the M7) may
  // contract this difference into an FMA that keeps the product's rounding error.
  const S tol = std::numeric_limits<S>::epsilon() * S(0.1) * c.b.cwiseAbs().maxCoeff();
  CHECK((d.b - S(0.1) * c.b).cwiseAbs().maxCoeff() <= tol);
  CHECK(d.c(kVelZ) == Approx(-0.981));
}

TEST_CASE("zero-order hold is exact for a chain of integrators", "[model][linear]") {
  const VehicleParams<double> p;
  const auto c = continuousLinearModel(p);
  const double ts = 0.1;
  const auto d = discretize(c, ts, Discretization::kZeroOrderHold);
  // Position from pitch: s1 = g pitch t^2 / 2 for a held pitch: A(s1, pitch) = g Ts^2 / 2.
  CHECK(d.a(kPosX, kPitch) == Approx(9.81 * ts * ts / 2).epsilon(1e-12));
  CHECK(d.a(kPosX, kRateQ) == Approx(9.81 * ts * ts * ts / 6).epsilon(1e-12));
  // Gravity over one period: dv = -g Ts, ds = -g Ts^2 / 2.
  CHECK(d.c(kVelZ) == Approx(-9.81 * ts).epsilon(1e-12));
  CHECK(d.c(kPosZ) == Approx(-9.81 * ts * ts / 2).epsilon(1e-12));
  // A torque held over Ts reaches position after four integrations: B(s1, u) = g b Ts^4 / 24.
  CHECK(d.b(kPosX, 0) == Approx(9.81 * c.b(kRateQ, 0) * std::pow(ts, 4) / 24).epsilon(1e-10));
  // Semigroup property: two steps of Ts equal one of 2 Ts.
  const auto d2 = discretize(c, 2 * ts, Discretization::kZeroOrderHold);
  CHECK((d.a * d.a - d2.a).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((d.a * d.b + d.b - d2.b).cwiseAbs().maxCoeff() < 1e-12);
}

TEMPLATE_TEST_CASE("float and double discretisations agree", "[model][linear]", float) {
  const auto df = discretize(continuousLinearModel(VehicleParams<float>()), 0.1f,
                             Discretization::kZeroOrderHold);
  const auto dd = discretize(continuousLinearModel(VehicleParams<double>()), 0.1,
                             Discretization::kZeroOrderHold);
  CHECK((df.a.template cast<double>() - dd.a).cwiseAbs().maxCoeff() < 1e-5);
  CHECK((df.b.template cast<double>() - dd.b).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("matrix exponential of a rotation generator", "[model][expm]") {
  Eigen::Matrix2d w;
  const double angle = 2.5;  // large enough to need scaling and squaring
  w << 0, -angle, angle, 0;
  const Eigen::Matrix2d r = matrixExponential(w);
  CHECK(r(0, 0) == Approx(std::cos(angle)).margin(1e-13));
  CHECK(r(1, 0) == Approx(std::sin(angle)).margin(1e-13));
  Eigen::Matrix3d diag = Eigen::Vector3d(-3.0, 0.5, 7.0).asDiagonal();
  const Eigen::Matrix3d e = matrixExponential(diag);
  CHECK(e(2, 2) == Approx(std::exp(7.0)).epsilon(1e-12));
  CHECK(e(0, 0) == Approx(std::exp(-3.0)).epsilon(1e-12));
}
