// libFuzzer target: the signature checks on outside bytes. The input is taken as an LCM
// message on one of the airtube channels (first byte picks it) and checked as a receiver and
// as the log verifier would; then as the fields of a signed serial frame. A tag the fuzzer
// made up must never pass, a message signed here with the key must always pass once, and the
// same message again must be a replay.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "airtube/firmware/link/frame_authenticator.hpp"
#include "airtube/hil/signed_bus.hpp"

using namespace airtube;

namespace {
const link::SigningKey& fuzzKey() {
  static const link::SigningKey key = [] {
    link::SigningKey k;
    std::uint8_t bytes[link::kKeyBytes];
    for (std::size_t i = 0; i < link::kKeyBytes; ++i)
      bytes[i] = static_cast<std::uint8_t>(0x5A ^ i);
    k.set(bytes);
    return k;
  }();
  return key;
}
const char* kNames[] = {"STATE",         "ESC_COMMAND",       "MOTOR_FORCES",
                        "ESC_TELEMETRY", "CONTROLLER_STATUS", "HEARTBEAT_SIM",
                        "HEARTBEAT_FC",  "HEARTBEAT_HIL"};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // Built once: the channel names and a verifier (its replay memory does not matter here, as
  // nothing the fuzzer makes can be accepted).
  static const hil::Channels ch{"AIRTUBE_"};
  static const std::string channels[8] = {
      ch.prefix + kNames[0], ch.prefix + kNames[1], ch.prefix + kNames[2], ch.prefix + kNames[3],
      ch.prefix + kNames[4], ch.prefix + kNames[5], ch.prefix + kNames[6], ch.prefix + kNames[7]};
  static hil::LogVerifier verifier(fuzzKey(), ch);
  // Received at timestamp 1 (10 us after the signing epoch): the signed copy below is dated so.
  constexpr std::int64_t kReceiveUtime = (link::kTimestampEpochUnixS * 100000 + 1) * 10;
  const std::string& channel = channels[data[0] % 8];
  const std::uint8_t* msg = data + 1;
  const std::size_t n = size - 1;
  const link::AuthVerdict verdict = verifier.check(channel, msg, n, kReceiveUtime);
  if (verdict == link::AuthVerdict::kAccepted) std::abort();
  // The verifier computed the tag unless the message claimed no sender; then check it here.
  if (verdict == link::AuthVerdict::kUnsigned && hil::lcmTagValid(fuzzKey(), channel, msg, n)) {
    std::abort();
  }
  std::int8_t sender = 0;
  std::int64_t timestamp = 0;
  if (hil::readSignature(msg, n, sender, timestamp) != (n >= 15)) std::abort();
  // Signed here with the key: accepted once, then a replay (on one input in eight: it costs
  // three more tags, and the fuzzer's time is better spent on the refusals).
  if (n >= 15 && (data[0] & 0x38) == 0) {
    std::vector<std::uint8_t> copy(msg, msg + n);
    copy[n - 15] = static_cast<std::uint8_t>(hil::allowedSender(ch, channel));
    for (int i = 0; i < 8; ++i) copy[n - 14 + static_cast<std::size_t>(i)] = i == 7 ? 1 : 0;
    // Under the channel's key of its one sender, as the vehicle's processes sign.
    static const hil::KeyRing ring = hil::KeyRing::fromMaster(fuzzKey());
    hil::lcmTag(*ring.key(hil::allowedSender(ch, channel), channel), channel, copy.data(),
                copy.size(), copy.data() + n - link::kTagBytes);
    hil::LogVerifier fresh(fuzzKey(), ch);
    if (fresh.check(channel, copy.data(), copy.size(), kReceiveUtime) !=
        link::AuthVerdict::kAccepted) {
      std::abort();
    }
    if (fresh.check(channel, copy.data(), copy.size(), kReceiveUtime) !=
        link::AuthVerdict::kReplay) {
      std::abort();
    }
  }
  // The same bytes as a signed serial frame's fields.
  link::Frame f;
  f.is_signed = true;
  f.id = static_cast<std::uint8_t>(link::MessageId::kState);
  f.size = static_cast<std::uint8_t>(n > link::kMaxPayload ? link::kMaxPayload : n);
  for (std::size_t i = 0; i < f.size; ++i) f.payload[i] = msg[i];
  f.sender = data[0];
  for (std::size_t i = 0; i < link::kTagBytes && i < n; ++i) f.tag[i] = msg[n - 1 - i];
  f.timestamp = n;
  static link::FrameAuthenticator auth = [] {
    link::FrameAuthenticator a;
    a.configure(&fuzzKey(), link::SenderId::kBridge);
    return a;
  }();
  if (auth.check(f, 0) == link::AuthVerdict::kAccepted) std::abort();
  return 0;
}
