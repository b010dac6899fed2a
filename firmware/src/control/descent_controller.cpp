#include "airtube/firmware/control/descent_controller.hpp"

#include <cmath>

#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/model/state_layout.hpp"

namespace airtube::control {
namespace {
double clamp(double v, double lo, double hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}
}  // namespace

Eigen::Vector4d descentForces(const model::VehicleParams<double>& p, const DescentConfig& c,
                              const Eigen::Matrix<double, 12, 1>& x) {
  using namespace model;
  const double g = p.gravity_mps2;
  const double sink = x(kPosZ) > c.slow_height_m ? c.descent_rate_mps : c.slow_rate_mps;
  const double az = clamp(c.k_vertical_per_s * (-sink - x(kVelZ)), -c.max_vertical_accel_mps2,
                          c.max_vertical_accel_mps2);
  // Horizontal: stop, do not return anywhere (the position is not trusted any more than needed).
  const double ax = -c.k_horizontal_per_s * x(kVelX);
  const double ay = -c.k_horizontal_per_s * x(kVelY);
  const double cy = std::cos(x(kYaw)), sy = std::sin(x(kYaw));
  const double pitch_ref = clamp((cy * ax + sy * ay) / g, -c.max_tilt_rad, c.max_tilt_rad);
  const double roll_ref = clamp((sy * ax - cy * ay) / g, -c.max_tilt_rad, c.max_tilt_rad);
  const double tilt = std::cos(x(kRoll)) * std::cos(x(kPitch));
  const double thrust_n = clamp(p.mass_kg * (g + az) / (tilt > 0.5 ? tilt : 0.5),
                                0.3 * p.mass_kg * g, 1.5 * p.mass_kg * g);
  Eigen::Vector4d wrench;
  wrench(0) = thrust_n;
  wrench(1) = p.jxx_kgm2 * (c.k_angle_per_s2 * (roll_ref - x(kRoll)) - c.k_rate_per_s * x(kRateP));
  wrench(2) =
      p.jyy_kgm2 * (c.k_angle_per_s2 * (pitch_ref - x(kPitch)) - c.k_rate_per_s * x(kRateQ));
  wrench(3) = -p.jzz_kgm2 * c.k_yaw_rate_per_s * x(kRateR);
  const Eigen::Vector4d f = wrenchToForces(p, wrench);
  return f.cwiseMax(p.motor_force_min_n).cwiseMin(p.motor_force_max_n);
}

}  // namespace airtube::control
