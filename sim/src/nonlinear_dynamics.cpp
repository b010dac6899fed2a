#include "airtube/sim/nonlinear_dynamics.hpp"

#include <cmath>

#include "airtube/firmware/model/mixer.hpp"

namespace airtube::sim {

using model::kPitch;
using model::kPosX;
using model::kRateP;
using model::kRateQ;
using model::kRateR;
using model::kRoll;
using model::kVelX;
using model::kYaw;

State nonlinearDerivative(const Params& params, const State& state, const Forces& forces_n) {
  const Eigen::Vector4d wrench = model::forcesToWrench(params, forces_n);
  const double thrust_n = wrench(0);
  const double roll = state(kRoll), pitch = state(kPitch), yaw = state(kYaw);
  const double p = state(kRateP), q = state(kRateQ), r = state(kRateR);
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);

  State d;
  d.segment<3>(kPosX) = state.segment<3>(kVelX);

  // Third column of R = Rz(yaw) Ry(pitch) Rx(roll): the body 3-axis in the world frame.
  const Eigen::Vector3d body_z(cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp);
  d.segment<3>(kVelX) = (thrust_n / params.mass_kg) * body_z;
  d(kVelX + 2) -= params.gravity_mps2;

  // Euler-angle rates from body rates (singular at pitch = +-90 deg, far outside the envelope).
  const double tp = sp / cp;
  d(kRoll) = p + sr * tp * q + cr * tp * r;
  d(kPitch) = cr * q - sr * r;
  d(kYaw) = (sr * q + cr * r) / cp;

  // Euler's equations with a diagonal inertia tensor.
  const double jx = params.jxx_kgm2, jy = params.jyy_kgm2, jz = params.jzz_kgm2;
  d(kRateP) = (wrench(1) + (jy - jz) * q * r) / jx;
  d(kRateQ) = (wrench(2) + (jz - jx) * p * r) / jy;
  d(kRateR) = (wrench(3) + (jx - jy) * p * q) / jz;
  return d;
}

}  // namespace airtube::sim
