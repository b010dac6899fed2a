#include "airtube/firmware/esc/esc_commander.hpp"

namespace airtube::esc {

EscCommander::Frames EscCommander::command(const Eigen::Vector4d& force_n, double t_s,
                                           bool telemetry) {
  Frames f;
  for (int i = 0; i < kNumEscs; ++i) {
    if (!started_[i]) {
      started_[i] = true;
      start_s_[i] = t_s;
    }
    if (escArmingDone(i, t_s)) {
      f.word[i] = encodeDshot(curve_.throttleFor(force_n(i)), telemetry);
      f.throttle_mask = static_cast<std::uint8_t>(f.throttle_mask | (1u << i));
    } else {
      f.word[i] = encodeDshot(kDshotStop, telemetry);
    }
  }
  f.armed = f.throttle_mask == 0x0F;
  return f;
}

EscCommander::Frames EscCommander::stop(bool telemetry) {
  reset();
  Frames f;
  for (auto& w : f.word) w = encodeDshot(kDshotStop, telemetry);
  return f;
}

void EscCommander::rearm(int esc, double t_s) {
  if (esc < 0 || esc >= kNumEscs) return;
  started_[esc] = true;
  start_s_[esc] = t_s;
}

bool EscCommander::armingDone(double t_s) const {
  for (int i = 0; i < kNumEscs; ++i) {
    if (!escArmingDone(i, t_s)) return false;
  }
  return true;
}

}  // namespace airtube::esc
