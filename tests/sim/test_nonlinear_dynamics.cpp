#include <catch2/catch.hpp>

#include "airtube/firmware/model/mixer.hpp"
#include "airtube/sim/nonlinear_dynamics.hpp"

using namespace airtube;
using sim::Forces;
using sim::State;

namespace {
State hoverState() {
  State s = State::Zero();
  s(model::kPosZ) = 100.0;
  return s;
}
}  // namespace

TEST_CASE("hover trim gives a zero state derivative", "[sim][dynamics]") {
  for (auto set : {model::InertiaSet::kTable1, model::InertiaSet::kMotorPointMasses}) {
    const auto params = sim::Params::withInertia(set);
    const State d = sim::nonlinearDerivative(params, hoverState(), model::hoverForces(params));
    CHECK(d.cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("Jacobians at hover equal the paper's Ac and Bc", "[sim][dynamics]") {
  for (auto set : {model::InertiaSet::kTable1, model::InertiaSet::kMotorPointMasses}) {
    const auto params = sim::Params::withInertia(set);
    const auto linear = model::continuousLinearModel(params);
    const State x0 = hoverState();
    const Forces u0 = model::hoverForces(params);

    // Central differences; steps chosen for the scale of each variable.
    const double hx = 1e-6;
    Eigen::Matrix<double, 12, 12> a_fd;
    for (int j = 0; j < 12; ++j) {
      State plus = x0, minus = x0;
      plus(j) += hx;
      minus(j) -= hx;
      a_fd.col(j) = (sim::nonlinearDerivative(params, plus, u0) -
                     sim::nonlinearDerivative(params, minus, u0)) /
                    (2 * hx);
    }
    const double hu = 1e-2;  // newtons
    Eigen::Matrix<double, 12, 4> b_fd;
    for (int j = 0; j < 4; ++j) {
      Forces plus = u0, minus = u0;
      plus(j) += hu;
      minus(j) -= hu;
      b_fd.col(j) = (sim::nonlinearDerivative(params, x0, plus) -
                     sim::nonlinearDerivative(params, x0, minus)) /
                    (2 * hu);
    }
    CHECK((a_fd - linear.a).cwiseAbs().maxCoeff() < 1e-6);
    CHECK((b_fd - linear.b).cwiseAbs().maxCoeff() < 1e-6);
    // Affine term: the derivative at zero force is the gravity column.
    const State d0 = sim::nonlinearDerivative(params, x0, Forces::Zero());
    CHECK((d0 - linear.gravity).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("gyroscopic coupling matches the paper's term", "[sim][dynamics]") {
  const sim::Params params;
  State s = hoverState();
  s(model::kRateP) = 0.2;
  s(model::kRateQ) = -0.1;
  s(model::kRateR) = 0.3;
  const State d = sim::nonlinearDerivative(params, s, model::hoverForces(params));
  const double c = (params.jxx_kgm2 - params.jzz_kgm2) / params.jxx_kgm2;
  CHECK(d(model::kRateP) == Approx(c * (-0.1) * 0.3));
  CHECK(d(model::kRateQ) == Approx(-c * 0.2 * 0.3));
  CHECK(d(model::kRateR) == Approx(0.0).margin(1e-15));
}

TEST_CASE("a tilted thrust vector points along the body axis", "[sim][dynamics]") {
  const sim::Params params;
  State s = hoverState();
  s(model::kPitch) = 0.3;
  s(model::kYaw) = 0.5 * M_PI;  // body x axis points north
  const State d = sim::nonlinearDerivative(params, s, model::hoverForces(params));
  const double a = params.gravity_mps2;
  CHECK(d(model::kVelX) == Approx(0.0).margin(1e-12));
  CHECK(d(model::kVelY) == Approx(a * std::sin(0.3)));
  CHECK(d(model::kVelZ) == Approx(a * std::cos(0.3) - a));
}
