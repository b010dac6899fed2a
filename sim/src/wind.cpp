#include "airtube/sim/wind.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace airtube::sim {

Wind::Wind(const WindConfig& config) : config_(config), rng_(config.seed) {
  const double values[] = {config.mean_east_mps, config.mean_north_mps, config.gust_std_mps,
                           config.gust_tau_s};
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("Wind: a parameter is not finite");
  }
  if (config.gust_std_mps < 0 || config.gust_tau_s <= 0) {
    throw std::invalid_argument("Wind: gust_std_mps >= 0 and gust_tau_s > 0 are required");
  }
}

Eigen::Vector3d Wind::next(double dt_s) {
  const Eigen::Vector3d w(config_.mean_east_mps + gust_(0), config_.mean_north_mps + gust_(1),
                          gust_(2));
  if (config_.gust_std_mps > 0) {
    const double phi = std::exp(-dt_s / config_.gust_tau_s);
    const double scale = config_.gust_std_mps * std::sqrt(1 - phi * phi);
    for (int i = 0; i < 3; ++i) gust_(i) = phi * gust_(i) + scale * normal_(rng_);
  }
  return w;
}

}  // namespace airtube::sim
