#include "airtube/firmware/control/descent_controller.hpp"

#include <Eigen/LU>
#include <cmath>

#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/model/state_layout.hpp"

namespace airtube::control {
namespace {
double clamp(double v, double lo, double hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}
}  // namespace

Eigen::Vector4d forcesWithoutMotor(const model::VehicleParams<double>& p,
                                   const Eigen::Vector4d& wrench, int lost) {
  const Eigen::Matrix4d mixer = model::mixerMatrix(p);
  // The three motors left: thrust, roll and pitch are three equations in three forces.
  int left[3] = {0, 0, 0};
  for (int i = 0, n = 0; i < 4; ++i) {
    if (i != lost) left[n++] = i;
  }
  Eigen::Matrix3d a;
  for (int c = 0; c < 3; ++c) a.col(c) = mixer.block<3, 1>(0, left[c]);
  const Eigen::Vector3d f3 = a.inverse() * wrench.head<3>();
  Eigen::Vector4d f = Eigen::Vector4d::Zero();
  for (int c = 0; c < 3; ++c) f(left[c]) = f3(c);
  const int opposite = oppositeMotor(lost);
  if (f(opposite) >= 0) return f;
  // The opposite motor cannot pull: it stops, and the pair on the other diagonal gives the
  // thrust and the torque about the axis across that diagonal (the other axis is lost).
  const int k = (lost + 1) % 4, l = oppositeMotor(k);
  const Eigen::Vector2d column(mixer(1, k), mixer(2, k));  // motor l's is its negative
  const double difference_n = wrench.segment<2>(1).dot(column) / column.squaredNorm();
  f.setZero();
  f(k) = (wrench(0) + difference_n) / 2;
  f(l) = (wrench(0) - difference_n) / 2;
  return f;
}

Eigen::Vector4d descentForces(const model::VehicleParams<double>& p, const DescentConfig& c,
                              const Eigen::Matrix<double, 12, 1>& x, int lost_motor) {
  using namespace model;
  const double g = p.gravity_mps2;
  const bool motor_lost = lost_motor >= 0 && lost_motor < 4;
  double sink = x(kPosZ) > c.slow_height_m ? c.descent_rate_mps : c.slow_rate_mps;
  double accel_bound = c.max_vertical_accel_mps2;
  if (motor_lost) {
    // As fast as the brake from the ground up allows: v = slow + sqrt(2 a z).
    const double height_m = x(kPosZ) > 0 ? x(kPosZ) : 0;
    sink = std::fmin(c.motor_loss_rate_mps,
                     c.slow_rate_mps + std::sqrt(2 * c.motor_loss_brake_mps2 * height_m));
    accel_bound = c.motor_loss_brake_mps2;
  }
  const double k_vertical = motor_lost ? c.motor_loss_k_vertical_per_s : c.k_vertical_per_s;
  const double az = clamp(k_vertical * (-sink - x(kVelZ)), -accel_bound, accel_bound);
  // Horizontal: stop, do not return anywhere (the position is not trusted any more than needed).
  const double ax = -c.k_horizontal_per_s * x(kVelX);
  const double ay = -c.k_horizontal_per_s * x(kVelY);
  const double cy = std::cos(x(kYaw)), sy = std::sin(x(kYaw));
  const double pitch_ref = clamp((cy * ax + sy * ay) / g, -c.max_tilt_rad, c.max_tilt_rad);
  const double roll_ref = clamp((sy * ax - cy * ay) / g, -c.max_tilt_rad, c.max_tilt_rad);
  const double tilt = std::cos(x(kRoll)) * std::cos(x(kPitch));
  const double thrust_n = clamp(p.mass_kg * (g + az) / (tilt > 0.5 ? tilt : 0.5),
                                0.3 * p.mass_kg * g, (motor_lost ? 2.2 : 1.5) * p.mass_kg * g);
  Eigen::Vector4d wrench;
  wrench(0) = thrust_n;
  wrench(1) = p.jxx_kgm2 * (c.k_angle_per_s2 * (roll_ref - x(kRoll)) - c.k_rate_per_s * x(kRateP));
  wrench(2) =
      p.jyy_kgm2 * (c.k_angle_per_s2 * (pitch_ref - x(kPitch)) - c.k_rate_per_s * x(kRateQ));
  wrench(3) = -p.jzz_kgm2 * c.k_yaw_rate_per_s * x(kRateR);
  const Eigen::Vector4d f =
      motor_lost ? forcesWithoutMotor(p, wrench, lost_motor) : wrenchToForces(p, wrench);
  return f.cwiseMax(p.motor_force_min_n).cwiseMin(p.motor_force_max_n);
}

}  // namespace airtube::control
