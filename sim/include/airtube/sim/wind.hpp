#pragma once
/// @file
/// Wind and gusts, seeded and deterministic.
///
/// Model (docs/lcm.md "Wind"): the wind velocity is a mean (east, north) plus a gust on each of the
/// three axes, a first-order Gauss-Markov process (the simplest Dryden-like filter) with standard
/// deviation gust_std_mps and correlation time gust_tau_s, updated exactly once a period:
///   g(k+1) = e^{-T/tau} g(k) + gust_std sqrt(1 - e^{-2T/tau}) n(k),   n ~ N(0, 1).
/// The plant turns the wind into a force (aero.hpp): the drag on the vehicle's airspeed, or with
/// airspeed drag off the seed paper's model, a push of 1/2 rho CdA |w| w.

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace airtube::sim {

struct WindConfig {
  double mean_east_mps = 0, mean_north_mps = 0;
  double gust_std_mps = 0;
  double gust_tau_s = 2.0;
  std::uint64_t seed = 1;
  [[nodiscard]] bool enabled() const {
    return mean_east_mps != 0 || mean_north_mps != 0 || gust_std_mps > 0;
  }
};

class Wind {
 public:
  /// Throws std::invalid_argument for non-finite or negative parameters.
  explicit Wind(const WindConfig& config);
  /// The wind over the next period of length dt_s, advancing the gusts by one period.
  Eigen::Vector3d next(double dt_s);

 private:
  WindConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
};

}  // namespace airtube::sim
