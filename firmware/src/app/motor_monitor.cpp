#include "airtube/firmware/app/motor_monitor.hpp"

#include "airtube/firmware/model/mixer.hpp"
#include "airtube/firmware/model/state_layout.hpp"

namespace airtube::app {

void MotorMonitor::onResidual(const Eigen::Matrix<double, 12, 1>& measured,
                              const Eigen::Matrix<double, 12, 1>& predicted,
                              const Eigen::Vector4d& commanded_n) {
  if (lost_ != kNone) return;
  const Eigen::Matrix4d mixer = model::mixerMatrix(params_);
  // The wrench the vehicle did not get over the last period (N, N m): what the residual of the
  // vertical velocity and of the roll and pitch rates asks for.
  const double thrust_deficit_n =
      -params_.mass_kg * (measured(model::kVelZ) - predicted(model::kVelZ)) / period_s_;
  const Eigen::Vector2d torque_residual_nm(
      params_.jxx_kgm2 * (measured(model::kRateP) - predicted(model::kRateP)) / period_s_,
      params_.jyy_kgm2 * (measured(model::kRateQ) - predicted(model::kRateQ)) / period_s_);
  int best = kNone;
  double best_deficit_n = 0;
  for (int i = 0; i < 4; ++i) {
    if (commanded_n(i) < config_.min_command_n) continue;
    // Motor i short by d newtons turns the vehicle by -d times its mixer column.
    const Eigen::Vector2d column(mixer(1, i), mixer(2, i));
    const double torque_deficit_n = -torque_residual_nm.dot(column) / column.squaredNorm();
    const double bound_n = config_.residual_share * commanded_n(i);
    if (torque_deficit_n > bound_n && thrust_deficit_n > bound_n &&
        torque_deficit_n > best_deficit_n) {
      best = i;
      best_deficit_n = torque_deficit_n;
    }
  }
  if (best == kNone) {
    suspect_ = kNone;
    suspect_steps_ = 0;
    return;
  }
  suspect_steps_ = best == suspect_ ? suspect_steps_ + 1 : 1;
  suspect_ = best;
  if (suspect_steps_ >= config_.residual_steps) declare(best);
}

void MotorMonitor::onTelemetry(const MotorTelemetry& t, const Eigen::Vector4d& commanded_n) {
  if (lost_ != kNone) return;
  for (int i = 0; i < 4; ++i) {
    if (commanded_n(i) < config_.min_command_n) continue;
    double others_erpm = 0, others_current_a = 0;
    int others = 0;
    for (int j = 0; j < 4; ++j) {
      if (j == i || commanded_n(j) < config_.min_command_n) continue;
      others_erpm += t.erpm[j];
      others_current_a += t.current_a[j];
      ++others;
    }
    if (others == 0) continue;
    const double mean_erpm = others_erpm / others, mean_current_a = others_current_a / others;
    const bool slow = mean_erpm > 0 && t.erpm[i] < config_.telemetry_share * mean_erpm;
    const bool no_current =
        mean_current_a > 0 && t.current_a[i] < config_.telemetry_share * mean_current_a;
    if (slow || no_current) {
      declare(i);
      return;
    }
  }
}

}  // namespace airtube::app
