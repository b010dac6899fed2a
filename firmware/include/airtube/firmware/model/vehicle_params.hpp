#pragma once
/// @file
/// Physical parameters of the passenger quadcopter (seed paper, Table 1).

#include <cmath>

namespace airtube::model {

/// Which moment-of-inertia set to use.
///
/// The paper states J from point masses at the motors, J_xx = sum m_M (s2^2 + s3^2). With the
/// 50 kg motor masses that formula gives J_xx = 900 and J_zz = 1800 kg m^2 (this is what the
/// authors' MATLAB code computes). Table 1 prints 1.44e4 / 2.88e4, which is the same formula with
/// the full 800 kg placed at each motor. Table 1 is the default because the paper's results were
/// reported with it; the point-mass set is the physically more plausible, more agile vehicle.
enum class InertiaSet { kTable1, kMotorPointMasses };

/// Vehicle parameters. All defaults are the paper's Table 1 (and the code's g and width).
template <typename Scalar>
struct VehicleParams {
  Scalar mass_kg = Scalar(800);                            ///< body 600 kg + 4 motors x 50 kg
  Scalar arm_length_m = Scalar(3);                         ///< rotor centre to centre of mass
  Scalar moment_arm_m = Scalar(3) / std::sqrt(Scalar(2));  ///< l in the mixer (arms at 45 deg)
  Scalar yaw_torque_per_thrust_m = Scalar(0.01);           ///< k: yaw torque per newton
  Scalar jxx_kgm2 = Scalar(1.44e4);
  Scalar jyy_kgm2 = Scalar(1.44e4);
  Scalar jzz_kgm2 = Scalar(2.88e4);
  Scalar gravity_mps2 = Scalar(9.81);
  Scalar motor_force_min_n = Scalar(0);
  Scalar motor_force_max_n = Scalar(9000);
  Scalar vehicle_width_m = Scalar(2);  ///< used to shrink the tube by width / 2

  /// Parameters with the chosen inertia set; everything else from Table 1.
  static VehicleParams withInertia(InertiaSet set) {
    VehicleParams p;
    if (set == InertiaSet::kMotorPointMasses) {
      p.jxx_kgm2 = Scalar(900);
      p.jyy_kgm2 = Scalar(900);
      p.jzz_kgm2 = Scalar(1800);
    }
    return p;
  }

  /// Force of each motor that balances gravity with the body level: m g / 4.
  Scalar hoverForcePerMotorN() const { return mass_kg * gravity_mps2 / Scalar(4); }

  /// True when every value is finite and physically meaningful.
  [[nodiscard]] bool isValid() const {
    const Scalar values[] = {
        mass_kg,           arm_length_m,      moment_arm_m,   yaw_torque_per_thrust_m,
        jxx_kgm2,          jyy_kgm2,          jzz_kgm2,       gravity_mps2,
        motor_force_min_n, motor_force_max_n, vehicle_width_m};
    for (Scalar v : values) {
      if (!std::isfinite(v)) return false;
    }
    return mass_kg > 0 && moment_arm_m > 0 && yaw_torque_per_thrust_m > 0 && jxx_kgm2 > 0 &&
           jyy_kgm2 > 0 && jzz_kgm2 > 0 && gravity_mps2 > 0 && motor_force_min_n >= 0 &&
           motor_force_max_n > motor_force_min_n && vehicle_width_m >= 0 &&
           4 * motor_force_max_n > mass_kg * gravity_mps2;
  }
};

}  // namespace airtube::model
