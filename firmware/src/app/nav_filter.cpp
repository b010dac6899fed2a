#include "airtube/firmware/app/nav_filter.hpp"

#include <cmath>

#include "airtube/firmware/model/state_layout.hpp"

namespace airtube::app {

bool NavFilter::setup(const model::VehicleParams<double>& params, const NavFilterConfig& config) {
  const bool ok = std::isfinite(config.latency_s) && config.latency_s >= 0 &&
                  config.latency_s <= 0.1 && config.gate_position_m > 0 &&
                  config.gate_velocity_mps > 0 && config.gate_angle_rad > 0 &&
                  config.max_rejects >= 0;
  if (!ok) return false;
  config_ = config;
  if (config.latency_s > 0) {
    latency_model_ = model::discretize(model::continuousLinearModel(params), config.latency_s,
                                       model::Discretization::kZeroOrderHold);
  }
  consecutive_rejects_ = 0;
  counters_ = {};
  return true;
}

NavFilter::State NavFilter::compensate(const State& measured, const Eigen::Vector4d& force_n,
                                       const Eigen::Vector3d& extra_accel_mps2) const {
  if (config_.latency_s <= 0) return measured;
  const double l = config_.latency_s;
  State x = latency_model_.a * measured + latency_model_.b * force_n + latency_model_.c;
  // A constant acceleration over l: 1/2 a l^2 on position, a l on velocity.
  x.segment<3>(model::kPosX) += 0.5 * extra_accel_mps2 * l * l;
  x.segment<3>(model::kVelX) += extra_accel_mps2 * l;
  return x;
}

NavFilter::State NavFilter::gate(const State& x, const State* prediction) {
  if (prediction == nullptr) {
    consecutive_rejects_ = 0;
    return x;
  }
  const State& p = *prediction;
  bool jump = false;
  for (int a = 0; a < 3; ++a) {
    jump = jump || std::fabs(x(model::kPosX + a) - p(model::kPosX + a)) > config_.gate_position_m;
    jump = jump || std::fabs(x(model::kVelX + a) - p(model::kVelX + a)) > config_.gate_velocity_mps;
  }
  jump = jump || std::fabs(x(model::kRoll) - p(model::kRoll)) > config_.gate_angle_rad ||
         std::fabs(x(model::kPitch) - p(model::kPitch)) > config_.gate_angle_rad;
  if (!jump) {
    consecutive_rejects_ = 0;
    return x;
  }
  if (consecutive_rejects_ >= config_.max_rejects) {
    consecutive_rejects_ = 0;
    ++counters_.resyncs;
    return x;
  }
  ++consecutive_rejects_;
  ++counters_.rejected;
  return p;
}

}  // namespace airtube::app
