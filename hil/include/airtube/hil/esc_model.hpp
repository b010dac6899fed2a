#pragma once
/// @file
/// Four ESCs and their motors as the bridge models them: each decodes DShot frames, arms only
/// after a steady zero-throttle signal, holds the rotor speed commanded by the throttle through a
/// first-order lag, cuts the motor when frames stop arriving, and answers telemetry requests with
/// KISS-style values. Host code (the bridge), but deterministic and heap-free, so that the
/// in-process flight can run the very same model.

#include <array>
#include <cstdint>

#include "airtube/firmware/esc/dshot.hpp"

namespace airtube::hil {

/// Documented behaviour of the modelled ESC and motor (docs/lcm.md "The ESC bridge").
struct EscConfig {
  double arming_time_s = 0.3;      ///< valid value-0 frames for this long arm the ESC
  double signal_timeout_s = 0.25;  ///< no valid frame for this long: motor cut, disarmed
  double time_constant_s = 0.05;   ///< rotor-speed lag (first order)
  double max_force_n = 9000;       ///< thrust at full throttle
  double max_rpm = 600;            ///< rotor speed at full throttle
  int pole_pairs = 7;              ///< eRPM = rpm x pole pairs
  double bus_voltage_v = 400;      ///< battery bus, sagging with load (below)
  double bus_resistance_ohm = 0.05;
  double efficiency = 0.8;  ///< electrical to ideal induced power
  double rotor_disk_area_m2 = 12.566;
  double air_density_kgpm3 = 1.225;
  double ambient_c = 20;
  double thermal_time_constant_s = 120;
  double temperature_rise_c_per_kw = 0.4;  ///< steady rise per kW of loss
};

/// What one ESC has counted since reset.
struct EscCounters {
  std::uint32_t frames_ok = 0;
  std::uint32_t bad_checksum = 0;       ///< dropped: checksum mismatch
  std::uint32_t commands_ignored = 0;   ///< values 1..47: not applied (no special commands)
  std::uint32_t throttle_disarmed = 0;  ///< throttle frames before arming: not applied
  std::uint32_t signal_loss_cuts = 0;
  std::uint32_t telemetry_requests = 0;
};

/// KISS-style telemetry of one ESC (the values of its 10-byte frame).
struct EscTelemetry {
  std::int32_t temperature_c = 0;
  std::int32_t voltage_cv = 0;  ///< 0.01 V
  std::int32_t current_ca = 0;  ///< 0.01 A
  std::int32_t consumption_mah = 0;
  std::int32_t erpm_hundreds = 0;  ///< eRPM / 100
};

class Esc {
 public:
  explicit Esc(const EscConfig& config = {}) : config_(config) {}

  /// A frame received at t_s. Returns false when it was dropped (bad checksum).
  [[nodiscard]] bool onFrame(std::uint16_t frame, double t_s);
  /// Advances the motor from t_s by dt_s; returns the mean thrust over the interval (N).
  double advance(double t_s, double dt_s);

  [[nodiscard]] bool armed() const { return armed_; }
  double speedShare() const { return speed_; }
  double forceN() const { return config_.max_force_n * speed_ * speed_; }
  const EscCounters& counters() const { return counters_; }
  EscTelemetry telemetry() const;
  /// True once after a frame asked for telemetry (the bridge then publishes it).
  [[nodiscard]] bool takeTelemetryRequest();

 private:
  EscConfig config_;
  EscCounters counters_;
  bool armed_ = false;
  bool seen_frame_ = false;
  double last_frame_s_ = 0;
  double zero_since_s_ = -1;  ///< start of the current run of value-0 frames; -1: none
  double target_ = 0;         ///< commanded speed share
  double speed_ = 0;          ///< actual speed share
  double temperature_c_ = 20;
  double consumed_mah_ = 0;
  double current_a_ = 0;
  bool telemetry_pending_ = false;
  bool temperature_set_ = false;
};

/// The four ESCs of the vehicle.
class EscBridgeModel {
 public:
  explicit EscBridgeModel(const EscConfig& config = {});
  /// Four frames received together at t_s; returns how many were dropped.
  int onFrames(const std::array<std::uint16_t, 4>& frames, double t_s);
  /// Mean motor forces over [t_s, t_s + dt_s].
  std::array<double, 4> advance(double t_s, double dt_s);
  const Esc& esc(int i) const { return esc_[static_cast<std::size_t>(i)]; }
  Esc& esc(int i) { return esc_[static_cast<std::size_t>(i)]; }

 private:
  std::array<Esc, 4> esc_;
};

}  // namespace airtube::hil
