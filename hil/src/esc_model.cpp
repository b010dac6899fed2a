#include "airtube/hil/esc_model.hpp"

#include <cmath>

namespace airtube::hil {

bool Esc::onFrame(std::uint16_t frame, double t_s) {
  esc::DshotFrame f;
  if (!esc::decodeDshot(frame, f)) {
    ++counters_.bad_checksum;
    return false;
  }
  ++counters_.frames_ok;
  seen_frame_ = true;
  last_frame_s_ = t_s;
  if (f.telemetry) {
    ++counters_.telemetry_requests;
    telemetry_pending_ = true;
  }
  switch (f.kind) {
    case esc::DshotKind::kStop:
      target_ = 0;
      if (zero_since_s_ < 0) zero_since_s_ = t_s;
      if (!armed_ && t_s - zero_since_s_ >= config_.arming_time_s - 1e-9) armed_ = true;
      break;
    case esc::DshotKind::kCommand:
      ++counters_.commands_ignored;
      break;
    case esc::DshotKind::kThrottle:
      zero_since_s_ = -1;
      if (armed_) {
        target_ = esc::ThrustCurve::speedShare(f.value);
      } else {
        ++counters_.throttle_disarmed;
      }
      break;
  }
  return true;
}

double Esc::advance(double t_s, double dt_s) {
  if (!temperature_set_) {
    temperature_c_ = config_.ambient_c;
    temperature_set_ = true;
  }
  // Signal loss: cut and disarm; the flight computer must send the arming sequence again.
  if (armed_ && (!seen_frame_ || t_s - last_frame_s_ > config_.signal_timeout_s + 1e-9)) {
    armed_ = false;
    target_ = 0;
    zero_since_s_ = -1;
    ++counters_.signal_loss_cuts;
  }
  if (!armed_) target_ = 0;
  // Exact mean of max_force s(t)^2 with s(t) = target + (s0 - target) e^{-t / tau}.
  const double s0 = speed_, st = target_, d = s0 - st;
  const double tau = config_.time_constant_s;
  double mean_sq = 0;
  if (tau > 0 && dt_s > 0) {
    const double e1 = std::exp(-dt_s / tau);
    const double e2 = e1 * e1;
    mean_sq =
        st * st + 2 * st * d * (tau / dt_s) * (1 - e1) + d * d * (tau / (2 * dt_s)) * (1 - e2);
    speed_ = st + d * e1;
  } else {
    speed_ = st;
    mean_sq = st * st;
  }
  const double mean_force = config_.max_force_n * mean_sq;
  // Electrical side: ideal induced power / efficiency, bus sag, heating toward a steady rise.
  const double thrust = forceN();
  const double induced_w =
      std::pow(thrust, 1.5) / std::sqrt(2 * config_.air_density_kgpm3 * config_.rotor_disk_area_m2);
  const double electrical_w = induced_w / config_.efficiency;
  current_a_ = electrical_w / config_.bus_voltage_v;
  consumed_mah_ += current_a_ * dt_s / 3.6;
  const double loss_kw = electrical_w * (1 - config_.efficiency) / 1000;
  const double steady_c = config_.ambient_c + config_.temperature_rise_c_per_kw * loss_kw;
  temperature_c_ +=
      (steady_c - temperature_c_) * (1 - std::exp(-dt_s / config_.thermal_time_constant_s));
  return mean_force;
}

EscTelemetry Esc::telemetry() const {
  EscTelemetry t;
  t.temperature_c =
      static_cast<std::int32_t>(std::lround(temperature_set_ ? temperature_c_ : config_.ambient_c));
  const double voltage = config_.bus_voltage_v - current_a_ * config_.bus_resistance_ohm;
  t.voltage_cv = static_cast<std::int32_t>(std::lround(voltage * 100));
  t.current_ca = static_cast<std::int32_t>(std::lround(current_a_ * 100));
  t.consumption_mah = static_cast<std::int32_t>(std::lround(consumed_mah_));
  const double erpm = speed_ * config_.max_rpm * config_.pole_pairs;
  t.erpm_hundreds = static_cast<std::int32_t>(std::lround(erpm / 100));
  return t;
}

bool Esc::takeTelemetryRequest() {
  const bool pending = telemetry_pending_;
  telemetry_pending_ = false;
  return pending;
}

EscBridgeModel::EscBridgeModel(const EscConfig& config)
    : esc_{Esc(config), Esc(config), Esc(config), Esc(config)} {}

int EscBridgeModel::onFrames(const std::array<std::uint16_t, 4>& frames, double t_s) {
  int dropped = 0;
  for (std::size_t i = 0; i < 4; ++i) dropped += esc_[i].onFrame(frames[i], t_s) ? 0 : 1;
  return dropped;
}

std::array<double, 4> EscBridgeModel::advance(double t_s, double dt_s) {
  std::array<double, 4> f{};
  for (std::size_t i = 0; i < 4; ++i) f[i] = esc_[i].advance(t_s, dt_s);
  return f;
}

}  // namespace airtube::hil
