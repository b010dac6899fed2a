#pragma once
/// @file
/// The mixer: motor forces to total thrust and body torques, and back.

#include <Eigen/Core>

#include "airtube/firmware/model/vehicle_params.hpp"

namespace airtube::model {

template <typename Scalar>
using Vector4 = Eigen::Matrix<Scalar, 4, 1>;
template <typename Scalar>
using Matrix4 = Eigen::Matrix<Scalar, 4, 4>;

/// Maps the four motor forces C_P1..C_P4 (N) to the wrench [C_sum (N), n1, n2, n3 (N m)]:
///   [[1, 1, 1, 1], [l, -l, -l, l], [-l, -l, l, l], [k, -k, k, -k]] (seed paper, section 3).
template <typename Scalar>
Matrix4<Scalar> mixerMatrix(const VehicleParams<Scalar>& p) {
  const Scalar l = p.moment_arm_m;
  const Scalar k = p.yaw_torque_per_thrust_m;
  Matrix4<Scalar> m;
  m << 1, 1, 1, 1,   //
      l, -l, -l, l,  //
      -l, -l, l, l,  //
      k, -k, k, -k;
  return m;
}

/// Inverse of the mixer. Its rows are mutually orthogonal, M M^T = diag(4, 4 l^2, 4 l^2, 4 k^2),
/// so the inverse is M^T diag(...)^-1: exact, no factorisation needed.
template <typename Scalar>
Matrix4<Scalar> inverseMixerMatrix(const VehicleParams<Scalar>& p) {
  const Scalar l = p.moment_arm_m;
  const Scalar k = p.yaw_torque_per_thrust_m;
  Vector4<Scalar> inv_gram;
  inv_gram << Scalar(1) / 4, Scalar(1) / (4 * l * l), Scalar(1) / (4 * l * l),
      Scalar(1) / (4 * k * k);
  return mixerMatrix(p).transpose() * inv_gram.asDiagonal();
}

/// Motor forces to wrench.
template <typename Scalar>
Vector4<Scalar> forcesToWrench(const VehicleParams<Scalar>& p, const Vector4<Scalar>& forces_n) {
  return mixerMatrix(p) * forces_n;
}

/// Wrench to motor forces (no saturation: callers clip to the motor limits).
template <typename Scalar>
Vector4<Scalar> wrenchToForces(const VehicleParams<Scalar>& p, const Vector4<Scalar>& wrench) {
  return inverseMixerMatrix(p) * wrench;
}

/// Hover trim: every motor at m g / 4.
template <typename Scalar>
Vector4<Scalar> hoverForces(const VehicleParams<Scalar>& p) {
  return Vector4<Scalar>::Constant(p.hoverForcePerMotorN());
}

}  // namespace airtube::model
