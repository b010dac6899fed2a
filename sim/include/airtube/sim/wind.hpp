#pragma once
/// @file
/// Wind and gusts, seeded and deterministic.
///
/// Model (README "Wind"): the wind velocity is a mean (east, north) plus a gust on each of the
/// three axes, a first-order Gauss-Markov process (the simplest Dryden-like filter) with standard
/// deviation gust_std_mps and correlation time gust_tau_s, updated exactly once a period:
///   g(k+1) = e^{-T/tau} g(k) + gust_std sqrt(1 - e^{-2T/tau}) n(k),   n ~ N(0, 1).
/// It pushes the vehicle with the drag of the wind itself, F = 1/2 rho CdA |w| w; the vehicle's
/// own airspeed drag is left out, as in the seed paper's model (adding it would need a drag term
/// in the controller's model too).

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace airtube::sim {

struct WindConfig {
  double mean_east_mps = 0, mean_north_mps = 0;
  double gust_std_mps = 0;
  double gust_tau_s = 2.0;
  double drag_area_m2 = 5.0;  ///< Cd A of the vehicle: 0.5 x 10 m^2 of frontal area
  double air_density_kgpm3 = 1.225;
  std::uint64_t seed = 1;
  bool enabled() const { return mean_east_mps != 0 || mean_north_mps != 0 || gust_std_mps > 0; }
};

class Wind {
 public:
  /// Throws std::invalid_argument for non-finite or negative parameters.
  explicit Wind(const WindConfig& config);
  /// The wind over the next period of length dt_s, advancing the gusts by one period.
  Eigen::Vector3d next(double dt_s);
  /// The force of a wind velocity on the vehicle (N).
  Eigen::Vector3d force(const Eigen::Vector3d& wind_mps) const;

 private:
  WindConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
};

}  // namespace airtube::sim
