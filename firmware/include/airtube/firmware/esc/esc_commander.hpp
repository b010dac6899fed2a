#pragma once
/// @file
/// The flight computer's side of the ESCs: turns commanded motor forces into DShot frames
/// through the inverse thrust curve, and sends each ESC its arming sequence first (value-0
/// frames for `arming_s`, longer than the ESCs' 0.3 s) so that it accepts throttle. Each ESC
/// arms on its own: re-arming one (rearm()) sends the sequence to that ESC alone while the
/// others keep their throttle. No heap.

#include <Eigen/Core>
#include <cstdint>

#include "airtube/firmware/esc/dshot.hpp"

namespace airtube::esc {

inline constexpr int kNumEscs = 4;

class EscCommander {
 public:
  struct Frames {
    std::uint16_t word[kNumEscs] = {0, 0, 0, 0};
    bool armed = false;              ///< all four frames carry throttle
    std::uint8_t throttle_mask = 0;  ///< bit i: frame i carries throttle (not a stop)
  };

  explicit EscCommander(double arming_s = 0.5, double max_force_n = 9000) : arming_s_(arming_s) {
    curve_.max_force_n = max_force_n;
  }

  /// Frames for time t_s. An ESC whose arming sequence has not started starts it now; until it
  /// has lasted arming_s that ESC's frame is a stop whatever its force. `telemetry` sets the
  /// request bit.
  Frames command(const Eigen::Vector4d& force_n, double t_s, bool telemetry = false);
  /// Frames that stop the motors (landed, disarmed); the next command() arms from scratch.
  Frames stop(bool telemetry = false);
  /// All four ESCs arm again at the next command (another flight).
  void reset() {
    for (bool& s : started_) s = false;
  }
  /// Every ESC taken as armed at t_s (its arming sequence done): a flight computer that rejoins
  /// a flight after a reset finds the ESCs running (one that is not says so in its telemetry
  /// and is re-armed alone).
  void assumeArmed(double t_s) {
    for (int i = 0; i < kNumEscs; ++i) {
      started_[i] = true;
      start_s_[i] = t_s - arming_s_;
    }
  }
  /// ESC `esc` alone runs its arming sequence again from t_s (it reported itself unarmed).
  void rearm(int esc, double t_s);
  /// True when every ESC's arming sequence is complete at t_s.
  [[nodiscard]] bool armingDone(double t_s) const;
  [[nodiscard]] bool escArmingDone(int esc, double t_s) const {
    return started_[esc] && t_s - start_s_[esc] >= arming_s_ - 1e-9;
  }
  const ThrustCurve& curve() const { return curve_; }

 private:
  ThrustCurve curve_;
  double arming_s_;
  double start_s_[kNumEscs] = {0, 0, 0, 0};
  bool started_[kNumEscs] = {false, false, false, false};
};

}  // namespace airtube::esc
