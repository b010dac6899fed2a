#include "airtube/firmware/esc/dshot.hpp"

#include <cmath>

namespace airtube::esc {

double ThrustCurve::speedShare(std::uint16_t throttle_value) {
  if (throttle_value < kDshotMinThrottle) return 0.0;
  const std::uint16_t v = throttle_value > kDshotMaxThrottle ? kDshotMaxThrottle : throttle_value;
  return static_cast<double>(v - kDshotMinThrottle) / kDshotThrottleSteps;
}

double ThrustCurve::forceAt(std::uint16_t throttle_value) const {
  const double x = speedShare(throttle_value);
  return max_force_n * x * x;
}

std::uint16_t ThrustCurve::throttleFor(double force_n) const {
  // NaN and negative forces give the lowest step; the comparison is written to catch NaN.
  if (!(force_n > 0)) return kDshotMinThrottle;
  if (force_n >= max_force_n) return kDshotMaxThrottle;
  const double steps = std::sqrt(force_n / max_force_n) * kDshotThrottleSteps;
  // The nearest of the two neighbouring steps in force (not in speed).
  const auto lo = static_cast<std::uint16_t>(std::floor(steps));
  const auto lo_value = static_cast<std::uint16_t>(kDshotMinThrottle + lo);
  const auto hi_value = static_cast<std::uint16_t>(lo_value + 1);
  if (hi_value > kDshotMaxThrottle) return kDshotMaxThrottle;
  return (force_n - forceAt(lo_value) <= forceAt(hi_value) - force_n) ? lo_value : hi_value;
}

}  // namespace airtube::esc
