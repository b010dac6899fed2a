// libFuzzer target: arbitrary 16-bit words (and times) into the DShot decoder and the ESC model
// of the bridge. Never a crash, never a force outside 0..9000 N, never a NaN.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/hil/esc_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  airtube::hil::Esc esc;
  double t = 0;
  for (std::size_t i = 0; i + 2 < size; i += 3) {
    const auto word = static_cast<std::uint16_t>(data[i] | (data[i + 1] << 8));
    airtube::esc::DshotFrame f;
    const bool ok = airtube::esc::decodeDshot(word, f);
    if (ok && airtube::esc::encodeDshot(f.value, f.telemetry) != word) std::abort();
    // The ESC takes exactly the frames the decoder takes.
    if (esc.onFrame(word, t) != ok) std::abort();
    const double dt = 0.001 * (1 + data[i + 2]);  // 1..256 ms
    const double force = esc.advance(t, dt);
    if (!std::isfinite(force) || force < 0 || force > 9000 + 1e-9) std::abort();
    t += dt;
  }
  return 0;
}
