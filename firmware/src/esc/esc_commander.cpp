#include "airtube/firmware/esc/esc_commander.hpp"

namespace airtube::esc {

EscCommander::Frames EscCommander::command(const Eigen::Vector4d& force_n, double t_s,
                                           bool telemetry) {
  if (!started_) {
    started_ = true;
    start_s_ = t_s;
  }
  Frames f;
  if (!armingDone(t_s)) {
    for (auto& w : f.word) w = encodeDshot(kDshotStop, telemetry);
    return f;
  }
  f.armed = true;
  for (int i = 0; i < 4; ++i) f.word[i] = encodeDshot(curve_.throttleFor(force_n(i)), telemetry);
  return f;
}

EscCommander::Frames EscCommander::stop(bool telemetry) {
  started_ = false;
  Frames f;
  for (auto& w : f.word) w = encodeDshot(kDshotStop, telemetry);
  return f;
}

}  // namespace airtube::esc
