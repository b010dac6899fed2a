// libFuzzer target: arbitrary bytes into the serial-link frame decoder (with and without the
// sequence check), every frame it accepts through the signature check and into every payload
// decoder. Must never crash, hang or read out of bounds; an unsigned frame it returns must
// re-encode to the same size, and no forged signed frame may pass the check.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "airtube/firmware/link/frame_authenticator.hpp"
#include "airtube/firmware/link/link_messages.hpp"

using namespace airtube::link;

namespace {
const SigningKey& fuzzKey() {
  static const SigningKey key = [] {
    SigningKey k;
    std::uint8_t bytes[kKeyBytes];
    for (std::size_t i = 0; i < kKeyBytes; ++i) bytes[i] = static_cast<std::uint8_t>(0x11 * i);
    k.set(bytes);
    return k;
  }();
  return key;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FrameDecoder decoder;
  decoder.setSequenceCheck(size > 0 && (data[0] & 1) != 0);
  FrameAuthenticator auth;
  auth.configure(&fuzzKey(), SenderId::kBridge);
  Frame f;
  for (std::size_t i = 0; i < size; ++i) {
    if (!decoder.push(data[i], f)) continue;
    if (f.size > kMaxPayload || !isKnownId(f.id)) std::abort();
    std::uint8_t again[kMaxFrame];
    if (!f.is_signed && encodeFrame(static_cast<MessageId>(f.id), f.seq, f.payload, f.size, again,
                                    sizeof again) != f.size + kOverhead) {
      std::abort();
    }
    // The fuzzer does not know the key: a 48-bit tag it made up must not pass (the chance that
    // one does is 2^-48 an input).
    if (auth.check(f, 0) == AuthVerdict::kAccepted) std::abort();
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
    if (stop.decode(f)) {           // a decoded name is printable text, then zeros to its end
      int end = 0;
      while (end < 48 && stop.name[end] != '\0') {
        if (stop.name[end] < 0x20 || stop.name[end] > 0x7e) std::abort();
        ++end;
      }
      if (end == 48) std::abort();
      for (int i = end; i < 48; ++i) {
        if (stop.name[i] != '\0') std::abort();
      }
    }
  }
  const LinkCounters& c = decoder.counters();
  if (c.frames_ok > size) std::abort();
  return 0;
}
