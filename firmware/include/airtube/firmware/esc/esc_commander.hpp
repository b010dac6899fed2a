#pragma once
/// @file
/// The flight computer's side of the ESCs: turns commanded motor forces into DShot frames
/// through the inverse thrust curve, and sends the arming sequence first (value-0 frames for
/// `arming_s`, longer than the ESCs' 0.3 s) so that the ESCs accept throttle. No heap.

#include <Eigen/Core>
#include <cstdint>

#include "airtube/firmware/esc/dshot.hpp"

namespace airtube::esc {

class EscCommander {
 public:
  struct Frames {
    std::uint16_t word[4] = {0, 0, 0, 0};
    bool armed = false;  ///< throttle frames (false: the arming sequence or a stop)
  };

  explicit EscCommander(double arming_s = 0.5, double max_force_n = 9000)
      : arming_s_(arming_s) {
    curve_.max_force_n = max_force_n;
  }

  /// Frames for time t_s. The first call starts the arming sequence; until it has lasted
  /// arming_s the frames are stops whatever the forces. `telemetry` sets the request bit.
  Frames command(const Eigen::Vector4d& force_n, double t_s, bool telemetry = false);
  /// Frames that stop the motors (after landing); the next command() re-arms from scratch.
  Frames stop(bool telemetry = false);
  void reset() { started_ = false; }
  bool armingDone(double t_s) const { return started_ && t_s - start_s_ >= arming_s_ - 1e-9; }
  const ThrustCurve& curve() const { return curve_; }

 private:
  ThrustCurve curve_;
  double arming_s_;
  double start_s_ = 0;
  bool started_ = false;
};

}  // namespace airtube::esc
