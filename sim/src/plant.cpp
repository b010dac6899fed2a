#include "airtube/sim/plant.hpp"

#include <stdexcept>

namespace airtube::sim {

void Plant::setWind(const Eigen::Vector3d& wind_mps) {
  if (!wind_mps.allFinite()) throw std::invalid_argument("plant: the wind is not finite");
  wind_mps_ = wind_mps;
}

}  // namespace airtube::sim
