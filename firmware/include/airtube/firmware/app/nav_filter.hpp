#pragma once
/// @file
/// What the flight computer does with a navigation solution before it flies it (docs/flying.md
/// "Navigation"):
///  1. **Latency.** The unit's solution is `latency_s` old when it arrives (documented by the
///     unit). It is moved on to the present with the controller's own model: the linear model
///     discretised exactly over the latency, the motor forces applied over it (the last command),
///     and the extra acceleration the controller assumes (its drag feed-forward and disturbance
///     estimate).
///  2. **Jumps.** The compensated state is compared with the controller's one-step prediction.
///     Beyond a gate on position, velocity or attitude it is implausible (a multipath jump, a
///     re-initialised filter): the prediction is flown instead and the rejection counted. After
///     `max_rejects` rejections in a row the measurement is taken again (counted as a re-sync):
///     the flight computer cannot know which of the two is wrong, and dead reckoning on its own
///     model would drift without end.
/// No heap; every size is fixed.

#include <Eigen/Core>
#include <cstdint>

#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/vehicle_params.hpp"

namespace airtube::app {

struct NavFilterConfig {
  double latency_s = 0;          ///< the unit's latency (0: none; at most one control period)
  double gate_position_m = 10;   ///< per axis, against the one-step prediction
  double gate_velocity_mps = 5;  ///< per axis
  double gate_angle_rad = 0.2;   ///< roll, pitch (about 11 deg)
  int max_rejects = 5;           ///< rejections in a row before the measurement is taken again
};

struct NavFilterCounters {
  std::uint32_t rejected = 0;  ///< solutions replaced by the prediction
  std::uint32_t resyncs = 0;   ///< measurements taken after max_rejects rejections in a row
};

class NavFilter {
 public:
  using State = Eigen::Matrix<double, 12, 1>;
  /// False for a latency that is negative, not finite or longer than 0.1 s, or bad gates.
  [[nodiscard]] bool setup(const model::VehicleParams<double>& params,
                           const NavFilterConfig& config);
  /// The solution `measured` (valid latency_s ago) moved on to now.
  State compensate(const State& measured, const Eigen::Vector4d& force_n,
                   const Eigen::Vector3d& extra_accel_mps2) const;
  /// The state to fly: `x`, or `*prediction` when x jumps from it beyond a gate (see above).
  /// With no prediction (the first state, after a fallback) x is taken as it is.
  State gate(const State& x, const State* prediction);
  /// Forgets the run of rejections (a new flight, a gap).
  void reset() { consecutive_rejects_ = 0; }
  const NavFilterCounters& counters() const { return counters_; }
  const NavFilterConfig& config() const { return config_; }

 private:
  NavFilterConfig config_;
  model::DiscreteLinearModel<double> latency_model_{};
  int consecutive_rejects_ = 0;
  NavFilterCounters counters_;
};

}  // namespace airtube::app
