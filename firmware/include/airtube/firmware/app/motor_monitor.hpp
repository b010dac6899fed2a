#pragma once
/// @file
/// Tells a stopped or failing motor from two independent signs (docs/motor-loss.md):
/// - the ESC's telemetry: a motor commanded well above idle whose rotor speed (or current) is a
///   small share of the other three's has stopped;
/// - the estimator's residual: the state measured against the controller's prediction of it.
///   A motor that delivers less than commanded leaves a thrust deficit and a roll/pitch torque
///   deficit along that motor's own column of the mixer. One step with both deficits beyond
///   half the motor's command makes it a suspect (the telemetry is then asked for every step);
///   two steps in a row, or the telemetry's word, make it lost.
/// A motor once declared lost stays lost: nothing on board can mend it in flight. No heap.

#include <Eigen/Core>
#include <cstdint>

#include "airtube/firmware/control/control_period.hpp"
#include "airtube/firmware/model/vehicle_params.hpp"

namespace airtube::app {

struct MotorMonitorConfig {
  double min_command_n = 500;  ///< a motor commanded below this is not judged
  /// Telemetry: below this share of the other three motors' mean speed (or current): stopped.
  double telemetry_share = 0.2;
  /// Residual: a deficit beyond this share of the motor's command, in thrust and in torque.
  double residual_share = 0.5;
  int residual_steps = 2;  ///< steps in a row with the residual's deficit: lost
};

/// One telemetry frame's speeds and currents (what a KISS/BLHeli telemetry frame carries).
struct MotorTelemetry {
  double erpm[4] = {0, 0, 0, 0};
  double current_a[4] = {0, 0, 0, 0};
};

class MotorMonitor {
 public:
  static constexpr int kNone = -1;

  void configure(const model::VehicleParams<double>& params, const MotorMonitorConfig& config,
                 double period_s) {
    params_ = params;
    config_ = config;
    period_s_ = period_s;
    reset();
  }
  void reset() {
    lost_ = kNone;
    suspect_ = kNone;
    suspect_steps_ = 0;
  }

  /// The residual of one step: the state measured now against the controller's prediction of
  /// it, made with `commanded_n` over the last period.
  void onResidual(const Eigen::Matrix<double, 12, 1>& measured,
                  const Eigen::Matrix<double, 12, 1>& predicted,
                  const Eigen::Vector4d& commanded_n);
  /// A telemetry frame answering the command of `commanded_n`.
  void onTelemetry(const MotorTelemetry& t, const Eigen::Vector4d& commanded_n);

  /// The motor (0..3) declared lost, or kNone.
  [[nodiscard]] int lost() const { return lost_; }
  /// A motor the residual points at but has not yet confirmed (kNone: none).
  [[nodiscard]] int suspect() const { return suspect_; }

 private:
  void declare(int motor) {
    if (lost_ == kNone) lost_ = motor;
  }

  model::VehicleParams<double> params_;
  MotorMonitorConfig config_;
  double period_s_ = control::kControlPeriodS;
  int lost_ = kNone, suspect_ = kNone, suspect_steps_ = 0;
};

}  // namespace airtube::app
