#include "airtube/sim/aero.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace airtube::sim {

void AeroConfig::validate() const {
  // 50 m^2 is far beyond any vehicle of this size: a value above it is a unit mistake.
  if (!std::isfinite(drag_area_m2) || drag_area_m2 < 0 || drag_area_m2 > 50) {
    throw std::invalid_argument("drag area must be in [0, 50] m^2, got " +
                                std::to_string(drag_area_m2));
  }
  if (!std::isfinite(air_density_kgpm3) || air_density_kgpm3 <= 0 || air_density_kgpm3 > 2) {
    throw std::invalid_argument("air density must be in (0, 2] kg/m^3, got " +
                                std::to_string(air_density_kgpm3));
  }
}

Eigen::Vector3d dragForceN(const AeroConfig& aero, const Eigen::Vector3d& velocity_mps,
                           const Eigen::Vector3d& wind_mps) {
  const Eigen::Vector3d air_mps = velocity_mps - wind_mps;
  return -0.5 * aero.air_density_kgpm3 * aero.drag_area_m2 * air_mps.norm() * air_mps;
}

double dragPowerW(const AeroConfig& aero, const Eigen::Vector3d& velocity_mps,
                  const Eigen::Vector3d& wind_mps) {
  const double airspeed_mps = (velocity_mps - wind_mps).norm();
  return 0.5 * aero.air_density_kgpm3 * aero.drag_area_m2 * airspeed_mps * airspeed_mps *
         airspeed_mps;
}

}  // namespace airtube::sim
