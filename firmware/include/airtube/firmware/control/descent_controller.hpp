#pragma once
/// @file
/// The failsafe's closed-loop descent: a fixed-gain state feedback that needs no QP and so
/// always computes. It levels the vehicle, brings its horizontal velocity to zero, sinks at
/// `descent_rate_mps` (slower near the ground) and damps the yaw rate. It is the rung of the
/// failsafe ladder below the position hold (docs/flight-core.md "The failsafe ladder").
///
/// Law (small angles about hover, the linear model's structure):
///  - vertical: a_z = k_vz (v_z,ref - v_z), thrust C = m (g + a_z) / (cos roll cos pitch);
///  - horizontal: a_h = -k_vh v_h, turned into roll and pitch through the yaw angle and
///    a = g (cos(yaw) pitch + sin(yaw) roll, sin(yaw) pitch - cos(yaw) roll), clamped;
///  - attitude: n = J (k_p (angle_ref - angle) - k_d rate) on roll and pitch, -J k_r r on yaw;
///  - the wrench goes through the inverse mixer and each force is clamped to the motor range.
/// No heap, no state between calls.

#include <Eigen/Core>

#include "airtube/firmware/model/vehicle_params.hpp"

namespace airtube::control {

struct DescentConfig {
  double descent_rate_mps = 1.5;    ///< sink rate above slow_height_m
  double slow_rate_mps = 0.5;       ///< sink rate below it (touch-down speed)
  double slow_height_m = 5.0;       ///< height above ground where the slow sink starts
  double k_vertical_per_s = 1.0;    ///< vertical velocity gain (1/s)
  double k_horizontal_per_s = 0.4;  ///< horizontal velocity gain (1/s)
  double max_tilt_rad = 0.26;       ///< 15 deg
  double k_angle_per_s2 = 4.0;      ///< attitude stiffness (rad/s^2 per rad): 2 rad/s
  double k_rate_per_s = 4.0;        ///< attitude damping (1/s): critically damped
  double k_yaw_rate_per_s = 1.0;
  double max_vertical_accel_mps2 = 3.0;
  /// With a motor lost: the sink rate above slow_height_m. The attitude about the lost motor's
  /// diagonal can then be pushed one way only, so a tilt that has begun keeps growing: a
  /// quicker descent ends it sooner (docs/motor-loss.md "Flying what is left").
  double motor_loss_rate_mps = 30.0;
  /// With a motor lost: the sink rate follows a braking profile from the ground up, at this
  /// deceleration (the two motors left can give well over the weight), to slow_rate_mps at
  /// touchdown; the vertical acceleration is bounded by it too.
  double motor_loss_brake_mps2 = 8.0;
  double motor_loss_k_vertical_per_s = 3.0;  ///< the vertical gain that flies that profile
};

inline constexpr int kNoLostMotor = -1;

/// Motor forces (N) of the descent law for state x (position, velocity, Euler angles, rates).
/// With `lost_motor` (0..3) that motor gets nothing: the thrust and the roll and pitch torques
/// go to the other three, the yaw torque is given up (it cannot be had without them), and where
/// that asks a negative force of the motor opposite the lost one, the pair left on the other
/// diagonal carries the thrust and the torque about the one axis it can turn.
[[nodiscard]] Eigen::Vector4d descentForces(const model::VehicleParams<double>& params,
                                            const DescentConfig& config,
                                            const Eigen::Matrix<double, 12, 1>& x,
                                            int lost_motor = kNoLostMotor);
/// The motor diagonally opposite motor i (0..3): 0-2, 1-3.
[[nodiscard]] constexpr int oppositeMotor(int i) {
  return (i + 2) % 4;
}
/// Forces that give `wrench`'s thrust and roll and pitch torques without motor `lost`, as
/// descentForces does (not yet clamped to the motors' range).
[[nodiscard]] Eigen::Vector4d forcesWithoutMotor(const model::VehicleParams<double>& params,
                                                 const Eigen::Vector4d& wrench, int lost);

}  // namespace airtube::control
