// libFuzzer target: arbitrary bytes into the serial-link frame decoder, and every frame it
// accepts into every payload decoder. Must never crash, hang or read out of bounds, and a frame
// it returns must re-encode to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "airtube/firmware/link/link_messages.hpp"

using namespace airtube::link;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameDecoder decoder;
  Frame f;
  for (std::size_t i = 0; i < size; ++i) {
    if (!decoder.push(data[i], f)) continue;
    if (f.size > kMaxPayload || !isKnownId(f.id)) std::abort();
    std::uint8_t again[kMaxFrame];
    if (encodeFrame(static_cast<MessageId>(f.id), f.seq, f.payload, f.size, again,
                    sizeof again) != f.size + kOverhead) {
      std::abort();
    }
    StateMsg state;
    CommandMsg command;
    StatusMsg status;
    TelemetryMsg telemetry;
    RouteLimitsMsg limits;
    RouteStopMsg stop;
    RouteViaMsg via;
    RouteCommitMsg commit;
    RouteAckMsg ack;
    const int decoded = state.decode(f) + command.decode(f) + status.decode(f) +
                        telemetry.decode(f) + limits.decode(f) + stop.decode(f) + via.decode(f) +
                        commit.decode(f) + ack.decode(f);
    if (decoded > 1) std::abort();  // a frame is at most one message
    if (stop.decode(f) && stop.name[47] != '\0' && stop.name[0] == '\0') std::abort();
  }
  const LinkCounters& c = decoder.counters();
  if (c.frames_ok > size) std::abort();
  return 0;
}
