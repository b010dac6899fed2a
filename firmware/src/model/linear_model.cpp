#include "airtube/firmware/model/linear_model.hpp"

#include "airtube/firmware/model/matrix_exponential.hpp"
#include "airtube/firmware/model/mixer.hpp"

namespace airtube::model {

template <typename Scalar>
ContinuousLinearModel<Scalar> continuousLinearModel(const VehicleParams<Scalar>& params) {
  ContinuousLinearModel<Scalar> model;
  model.a.setZero();
  model.b.setZero();
  model.gravity.setZero();
  const Scalar g = params.gravity_mps2;

  for (int axis = 0; axis < 3; ++axis) {
    model.a(kPosX + axis, kVelX + axis) = 1;   // ds = v
    model.a(kRoll + axis, kRateP + axis) = 1;  // d(angles) = body rates (small angles)
  }
  model.a(kVelX, kPitch) = g;  // nose down pitch accelerates along +x
  model.a(kVelY, kRoll) = -g;  // right roll accelerates along -y

  // Rows of the wrench: total thrust drives dv3, torques drive the body rates.
  const Matrix4<Scalar> mixer = mixerMatrix(params);
  model.b.row(kVelZ) = mixer.row(0) / params.mass_kg;
  model.b.row(kRateP) = mixer.row(1) / params.jxx_kgm2;
  model.b.row(kRateQ) = mixer.row(2) / params.jyy_kgm2;
  model.b.row(kRateR) = mixer.row(3) / params.jzz_kgm2;
  model.gravity(kVelZ) = -g;
  return model;
}

template <typename Scalar>
DiscreteLinearModel<Scalar> discretize(const ContinuousLinearModel<Scalar>& model, Scalar dt_s,
                                       Discretization method) {
  DiscreteLinearModel<Scalar> out;
  out.dt_s = dt_s;
  if (method == Discretization::kForwardEuler) {
    out.a = StateMatrix<Scalar>::Identity() + dt_s * model.a;
    out.b = dt_s * model.b;
    out.c = dt_s * model.gravity;
    return out;
  }
  // Exact hold: exp([[Ac, Bc, gc], [0, 0, 0]] Ts) = [[A, B, c], [0, I, 0], [0, 0, 1]].
  constexpr int kAug = kNumStates + kNumInputs + 1;
  Eigen::Matrix<Scalar, kAug, kAug> augmented = Eigen::Matrix<Scalar, kAug, kAug>::Zero();
  augmented.template block<kNumStates, kNumStates>(0, 0) = model.a * dt_s;
  augmented.template block<kNumStates, kNumInputs>(0, kNumStates) = model.b * dt_s;
  augmented.template block<kNumStates, 1>(0, kAug - 1) = model.gravity * dt_s;
  const Eigen::Matrix<Scalar, kAug, kAug> phi = matrixExponential(augmented);
  out.a = phi.template block<kNumStates, kNumStates>(0, 0);
  out.b = phi.template block<kNumStates, kNumInputs>(0, kNumStates);
  out.c = phi.template block<kNumStates, 1>(0, kAug - 1);
  return out;
}

template ContinuousLinearModel<float> continuousLinearModel(const VehicleParams<float>&);
template ContinuousLinearModel<double> continuousLinearModel(const VehicleParams<double>&);
template DiscreteLinearModel<float> discretize(const ContinuousLinearModel<float>&, float,
                                               Discretization);
template DiscreteLinearModel<double> discretize(const ContinuousLinearModel<double>&, double,
                                                Discretization);

}  // namespace airtube::model
