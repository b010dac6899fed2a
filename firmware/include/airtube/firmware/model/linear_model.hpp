#pragma once
/// @file
/// The linearised hover model of the seed paper (section 3) and its discretisation.

#include <Eigen/Core>

#include "airtube/firmware/model/state_layout.hpp"
#include "airtube/firmware/model/vehicle_params.hpp"

namespace airtube::model {

template <typename Scalar>
using StateVector = Eigen::Matrix<Scalar, kNumStates, 1>;
template <typename Scalar>
using InputVector = Eigen::Matrix<Scalar, kNumInputs, 1>;
template <typename Scalar>
using StateMatrix = Eigen::Matrix<Scalar, kNumStates, kNumStates>;
template <typename Scalar>
using InputMatrix = Eigen::Matrix<Scalar, kNumStates, kNumInputs>;

/// dz/dt = Ac z + Bc u + gc, linearised about hover with the motor forces u in N.
/// The affine term gc carries gravity: dv3 = (C_sum - m g) / m.
template <typename Scalar>
struct ContinuousLinearModel {
  StateMatrix<Scalar> a;
  InputMatrix<Scalar> b;
  StateVector<Scalar> gravity;
};

/// z(k+1) = A z(k) + B u(k) + c over one sample period.
template <typename Scalar>
struct DiscreteLinearModel {
  StateMatrix<Scalar> a;
  InputMatrix<Scalar> b;
  StateVector<Scalar> c;
  Scalar dt_s;
};

/// How to turn the continuous model into a discrete one.
enum class Discretization {
  kForwardEuler,   ///< z + Ts dz: the paper's choice
  kZeroOrderHold,  ///< exact for inputs held constant over the period
};

/// The paper's model: ds = v; dv1 = g pitch; dv2 = -g roll; dv3 = (C_sum - m g)/m;
/// d(roll, pitch, yaw) = (p, q, r); dp = n1/Jxx; dq = n2/Jyy; dr = n3/Jzz.
template <typename Scalar>
ContinuousLinearModel<Scalar> continuousLinearModel(const VehicleParams<Scalar>& params);

/// Discretises with sample period dt_s (the paper: 0.1 s, forward Euler).
template <typename Scalar>
DiscreteLinearModel<Scalar> discretize(const ContinuousLinearModel<Scalar>& model, Scalar dt_s,
                                       Discretization method);

extern template ContinuousLinearModel<float> continuousLinearModel(const VehicleParams<float>&);
extern template ContinuousLinearModel<double> continuousLinearModel(const VehicleParams<double>&);
extern template DiscreteLinearModel<float> discretize(const ContinuousLinearModel<float>&, float,
                                                      Discretization);
extern template DiscreteLinearModel<double> discretize(const ContinuousLinearModel<double>&, double,
                                                       Discretization);

}  // namespace airtube::model
