#pragma once
/// @file
/// The navigation unit the flight computer reads (docs/flying.md "Navigation"): the simulator
/// publishes its solution, not the truth. Each component is the truth plus a slowly varying bias (a
/// first-order Gauss-Markov process, seeded) plus white noise, and the solution is `latency_s`
/// old when it is published: the state sent at step time t is the vehicle's at t - latency_s.
///
/// Two documented grades (one-sigma values; position per axis, east / north / up):
///
/// | grade | position bias (h / v) | position noise | velocity bias / noise | attitude bias / noise
/// | rate noise | bias tau | latency |
/// |---|---|---|---|---|---|---|---|
/// | `gnss-ins`: SBAS GNSS (WAAS-class) with a tactical MEMS INS | 0.6 / 1.0 m | 0.10 m | 0.03 /
/// 0.02 m/s | 0.10 / 0.02 deg (yaw 0.3 deg bias) | 0.05 deg/s | 120 s | 50 ms | | `rtk`: RTK-fixed
/// GNSS with the same INS | 0.015 / 0.025 m | 0.01 m | 0.01 / 0.01 m/s | 0.05 / 0.01 deg (yaw 0.1
/// deg bias) | 0.05 deg/s | 300 s | 20 ms |
///
/// `truth`: no error, no latency (the seed paper's assumption).
///
/// Near the ground the height comes from a laser altimeter, as on any vehicle that must land on
/// a spot: the vertical bias fades out below 20 m above the ground (none below 5 m), so that a
/// vehicle on its skids reads as on the ground.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>

#include "airtube/sim/nonlinear_dynamics.hpp"
#include "airtube/sim/plant.hpp"

namespace airtube::sim {

enum class NavGrade { kTruth, kGnssIns, kRtk };

/// One-sigma error levels of a grade (SI: m, m/s, rad, rad/s, s).
struct NavErrorLevels {
  double position_bias_h_m = 0, position_bias_v_m = 0, position_noise_m = 0;
  double velocity_bias_mps = 0, velocity_noise_mps = 0;
  double attitude_bias_rad = 0, yaw_bias_rad = 0, attitude_noise_rad = 0;
  double rate_noise_radps = 0;
  double bias_tau_s = 100;
  double latency_s = 0;
};

/// The table above. Throws std::invalid_argument for an unknown name.
NavGrade navGradeFromName(const std::string& name);
const char* navGradeName(NavGrade grade);
NavErrorLevels navErrorLevels(NavGrade grade);

class NavigationUnit {
 public:
  NavigationUnit(NavGrade grade, std::uint64_t seed);
  /// The unit's solution for the true state `truth`, its biases moved on by dt_s (call once a
  /// period, with the state at the solution's time of validity).
  State measure(const State& truth, double dt_s);
  /// Heights below which the vertical bias fades (m above ground): all of it above the upper,
  /// none below the lower.
  static constexpr double kAltimeterFullM = 20, kAltimeterOnlyM = 5;
  const NavErrorLevels& levels() const { return levels_; }
  NavGrade grade() const { return grade_; }

 private:
  NavGrade grade_;
  NavErrorLevels levels_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  State bias_ = State::Zero();
  State bias_std_ = State::Zero();   // stationary one-sigma of each bias
  State noise_std_ = State::Zero();  // one-sigma of each white noise
};

/// One period of `plant` with `forces_n` held, `unit` sampled latency_s before its end (the
/// instant the next step's solution is valid): returns the solution, and in `error` the solution
/// minus the truth at that instant. Both flight loops (in-process and the LCM simulator) use it.
State advanceAndMeasure(Plant& plant, NavigationUnit& unit, const Forces& forces_n, double period_s,
                        State& error);

}  // namespace airtube::sim
