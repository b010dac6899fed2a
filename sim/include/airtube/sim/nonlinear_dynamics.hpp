#pragma once
/// @file
/// The seed paper's nonlinear rigid-body model (from the authors' code): ZYX Euler angles,
/// Euler-rate kinematics and the gyroscopic term.

#include <Eigen/Core>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/vehicle_params.hpp"

namespace airtube::sim {

using State = model::StateVector<double>;
using Forces = model::InputVector<double>;
using Params = model::VehicleParams<double>;

/// Time derivative of the state for motor forces `forces_n` (N), no ground contact:
///   ds = v
///   dv = (C_sum / m) R(roll, pitch, yaw) e3 - g e3,   R = Rz(yaw) Ry(pitch) Rx(roll)
///   d(roll, pitch, yaw) = W(roll, pitch) [p q r]
///   J d[p q r] = n - [p q r] x J [p q r]
/// Does not check its inputs; NonlinearPlant does that at its boundary.
State nonlinearDerivative(const Params& params, const State& state, const Forces& forces_n);

}  // namespace airtube::sim
