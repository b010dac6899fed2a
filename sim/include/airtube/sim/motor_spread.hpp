#pragma once
/// @file
/// The motors as built rather than as the controller assumes them (docs/flying.md "The vehicle as
/// built"): each motor's thrust is its commanded force times a scale (manufacturing, wear, a
/// damaged blade), reached through a first-order lag (rotor inertia, ESC response), and held within
/// the motor's range. Applied between the forces commanded for a period and the plant.

#include <Eigen/Core>

#include "airtube/sim/nonlinear_dynamics.hpp"

namespace airtube::sim {

struct MotorSpreadConfig {
  Eigen::Vector4d thrust_scale = Eigen::Vector4d::Ones();  ///< per motor; 1: as assumed
  Eigen::Vector4d lag_s = Eigen::Vector4d::Zero();         ///< per motor time constant; 0: none
  [[nodiscard]] bool active() const {
    return thrust_scale != Eigen::Vector4d::Ones() || !lag_s.isZero();
  }
  /// Throws std::invalid_argument for a scale outside [0.5, 1.5] or a lag outside [0, 1] s.
  void validate() const;
};

class MotorSpread {
 public:
  MotorSpread(const MotorSpreadConfig& config, const Params& params);
  /// The mean force of each motor over a period of dt_s with `commanded_n` held: the lagged
  /// response to the scaled command, its exact mean over the period, within the motor range.
  Forces apply(const Forces& commanded_n, double dt_s);
  void reset(const Forces& forces_n) { actual_n_ = forces_n; }

 private:
  MotorSpreadConfig config_;
  Params params_;
  Forces actual_n_ = Forces::Zero();  // each motor's force at the end of the last period
};

}  // namespace airtube::sim
