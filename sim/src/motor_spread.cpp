#include "airtube/sim/motor_spread.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace airtube::sim {

void MotorSpreadConfig::validate() const {
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(thrust_scale(i)) || thrust_scale(i) < 0.5 || thrust_scale(i) > 1.5) {
      throw std::invalid_argument("motor " + std::to_string(i + 1) +
                                  " thrust scale must be in [0.5, 1.5], got " +
                                  std::to_string(thrust_scale(i)));
    }
    if (!std::isfinite(lag_s(i)) || lag_s(i) < 0 || lag_s(i) > 1) {
      throw std::invalid_argument("motor " + std::to_string(i + 1) +
                                  " lag must be in [0, 1] s, got " + std::to_string(lag_s(i)));
    }
  }
}

MotorSpread::MotorSpread(const MotorSpreadConfig& config, const Params& params)
    : config_(config), params_(params) {
  config_.validate();
}

Forces MotorSpread::apply(const Forces& commanded_n, double dt_s) {
  Forces mean_n;
  for (int i = 0; i < 4; ++i) {
    const double target = config_.thrust_scale(i) * commanded_n(i);
    const double tau = config_.lag_s(i);
    if (tau <= 0) {
      actual_n_(i) = target;
      mean_n(i) = target;
    } else {
      // f(t) = target + (f0 - target) e^{-t/tau}: its mean over the period and its end value.
      const double decay = std::exp(-dt_s / tau);
      mean_n(i) = target + (actual_n_(i) - target) * tau / dt_s * (1 - decay);
      actual_n_(i) = target + (actual_n_(i) - target) * decay;
    }
    mean_n(i) = std::clamp(mean_n(i), params_.motor_force_min_n, params_.motor_force_max_n);
  }
  return mean_n;
}

}  // namespace airtube::sim
