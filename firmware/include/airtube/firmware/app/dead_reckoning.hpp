#pragma once
/// @file
/// The flight computer's own idea of where the vehicle is between states: the last state it
/// flew, moved on by the linear hover model in whole control periods with the forces it
/// commanded since. Two rungs need it:
///  - the navigation jump gate off the nominal rung (the MPC's own prediction exists only
///    there), so that one implausible state is refused on every rung, the descent included;
///  - the open-loop descent, which flies the descent law on this prediction: without fresh
///    states the vehicle is still levelled, slowed and sunk at the descent rate, as far as the
///    model is right (docs/flight-core.md "The failsafe ladder").
/// The model is exact for the attitude and the vertical axis of the nominal vehicle; it knows
/// no drag and no wind, so the horizontal prediction drifts with them. No heap.

#include <Eigen/Core>

#include "airtube/firmware/control/control_period.hpp"
#include "airtube/firmware/model/linear_model.hpp"
#include "airtube/firmware/model/vehicle_params.hpp"

namespace airtube::app {

class DeadReckoning {
 public:
  using State = Eigen::Matrix<double, 12, 1>;
  /// Most periods one predictAt() moves on (60 s): a longer gap is taken as that long.
  static constexpr int kMaxPeriodsPerCall = 600;

  /// Discretises the hover model of `params` over period_s (zero-order hold); forgets the state.
  void setup(const model::VehicleParams<double>& params, double period_s);
  /// The state x flown at mission time t_s, and the forces commanded from then on.
  void anchor(const State& x, double t_s, const Eigen::Vector4d& force_n);
  /// The forces commanded from the prediction's time on (the open-loop descent's own command).
  void hold(const Eigen::Vector4d& force_n) { force_n_ = force_n; }
  /// The prediction at mission time t_s: moved on with the held forces, one period at a time,
  /// to the last period boundary at or before t_s (never back). Requires anchored().
  [[nodiscard]] const State& predictAt(double t_s);
  [[nodiscard]] bool anchored() const { return anchored_; }
  /// Forgets the anchor (a new flight).
  void reset() { anchored_ = false; }

 private:
  model::DiscreteLinearModel<double> period_model_{};
  State predicted_ = State::Zero();
  Eigen::Vector4d force_n_ = Eigen::Vector4d::Zero();
  double predicted_t_s_ = 0;
  double period_s_ = control::kControlPeriodS;
  bool anchored_ = false;
};

}  // namespace airtube::app
