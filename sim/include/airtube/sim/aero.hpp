#pragma once
/// @file
/// The vehicle's aerodynamic drag on its airspeed (docs/flying.md "Drag").
///
///   F_drag = -1/2 rho CdA |v - w| (v - w)      (N, world frame; v ground velocity, w wind)
///
/// CdA is one lumped drag area for the whole vehicle (the "equivalent flat-plate area" of
/// helicopter practice: cabin, arms, skids, motor nacelles and the rotors' hubs and in-plane
/// drag), the same in every direction. Light helicopters of about a tonne have 0.8 to 1.2 m^2; a
/// multicopter with open arms, four rotor hubs and skids has more. The default is 1.5 m^2, the
/// range worth studying 0.8 to 3 m^2 (--drag-area). At 50 m/s it takes 2.3 kN (115 kW), which
/// needs 16 deg of tilt in level flight without wind.
///
/// With `airspeed_drag` off the plant is the seed paper's model: nothing depends on airspeed, and
/// a wind pushes the vehicle with the drag of the wind alone, 1/2 rho CdA |w| w (the force above
/// with v = 0), held over a period.

#include <Eigen/Core>

namespace airtube::sim {

struct AeroConfig {
  bool airspeed_drag = true;
  double drag_area_m2 = 1.5;  ///< Cd A (m^2), range 0.8 to 3 (above)
  double air_density_kgpm3 = 1.225;
  /// Throws std::invalid_argument naming the value that is not finite or out of range.
  void validate() const;
};

/// -1/2 rho CdA |v - w| (v - w), in N.
Eigen::Vector3d dragForceN(const AeroConfig& aero, const Eigen::Vector3d& velocity_mps,
                           const Eigen::Vector3d& wind_mps);

/// Power the drag takes from the vehicle (W): 1/2 rho CdA |v - w|^3.
double dragPowerW(const AeroConfig& aero, const Eigen::Vector3d& velocity_mps,
                  const Eigen::Vector3d& wind_mps);

}  // namespace airtube::sim
