#include "airtube/hil/signed_bus.hpp"
#include "airtube/hil/diagnostic.hpp"

#include <cstdio>

#include "airtube/firmware/crypto/sha256.hpp"

namespace airtube::hil {

void lcmTag(const link::SigningKey& key, const std::string& channel, const std::uint8_t* data,
            std::size_t size, std::uint8_t tag[link::kTagBytes]) {
  link::TagBuilder b(key);
  b.add(reinterpret_cast<const std::uint8_t*>(channel.data()), channel.size());
  b.addU8(0);
  b.add(data, size >= link::kTagBytes ? size - link::kTagBytes : 0);
  b.finish(tag);
}

bool lcmTagValid(const link::SigningKey& key, const std::string& channel, const std::uint8_t* data,
                 std::size_t size) {
  if (size < link::kTagBytes) return false;
  std::uint8_t expected[link::kTagBytes];
  lcmTag(key, channel, data, size, expected);
  return crypto::equalConstantTime(expected, data + size - link::kTagBytes, link::kTagBytes);
}

bool readSignature(const std::uint8_t* data, std::size_t size, std::int8_t& sender,
                   std::int64_t& timestamp) {
  constexpr std::size_t kFieldBytes = 1 + 8 + link::kTagBytes;
  if (data == nullptr || size < kFieldBytes) return false;
  const std::uint8_t* p = data + size - kFieldBytes;
  sender = static_cast<std::int8_t>(p[0]);
  std::uint64_t t = 0;
  for (int i = 0; i < 8; ++i) t = t << 8 | p[1 + i];
  timestamp = static_cast<std::int64_t>(t);
  return true;
}

link::SenderId allowedSender(const Channels& ch, const std::string& channel) {
  if (channel == ch.state() || channel == ch.truth() || channel == ch.heartbeat("SIM") ||
      channel == ch.world("SIM")) {
    return link::SenderId::kSimulator;
  }
  if (channel == ch.escCommand() || channel == ch.controllerStatus() ||
      channel == ch.heartbeat("FC") || channel == ch.mission()) {
    return link::SenderId::kFlightComputer;
  }
  if (channel == ch.escCommand(Computer::kB) || channel == ch.controllerStatus(Computer::kB) ||
      channel == ch.fcHeartbeat(Computer::kB) || channel == ch.mission(Computer::kB)) {
    return link::SenderId::kStandbyComputer;
  }
  if (channel == ch.motorForces() || channel == ch.escTelemetry() ||
      channel == ch.heartbeat("HIL") || channel == ch.world("HIL") ||
      channel == ch.routeHandover()) {
    return link::SenderId::kBridge;
  }
  if (channel == ch.recorderAck() || channel == ch.heartbeat("REC")) {
    return link::SenderId::kRecorder;
  }
  return link::SenderId::kNone;
}

link::AuthVerdict checkLcmSignature(const KeyRing& ring, link::ReplayGuard& guard,
                                    const std::string& channel, const std::uint8_t* data,
                                    std::size_t size, link::SenderId from, std::uint64_t now_10us) {
  std::int8_t sender = 0;
  std::int64_t timestamp = 0;
  if (!readSignature(data, size, sender, timestamp) || sender == 0) {
    return link::AuthVerdict::kUnsigned;
  }
  // The key is the claimed sender's for this channel: one this ring does not hold (a sender
  // this receiver takes nothing from there, or no sender at all) cannot be checked: refused as
  // the wrong sender.
  const link::SigningKey* key = ring.key(static_cast<link::SenderId>(sender), channel);
  if (key == nullptr) return link::AuthVerdict::kWrongSender;
  if (!lcmTagValid(*key, channel, data, size)) return link::AuthVerdict::kBadSignature;
  if (from == link::SenderId::kNone || sender != static_cast<std::int8_t>(from)) {
    return link::AuthVerdict::kWrongSender;
  }
  if (timestamp < 0) return link::AuthVerdict::kOutOfWindow;
  const auto t = static_cast<std::uint64_t>(timestamp);
  const link::AuthVerdict v = guard.check(from, t, now_10us);
  if (v == link::AuthVerdict::kAccepted) guard.accept(from, t);
  return v;
}

void openSessionNow(link::ReplayGuard& guard) {
  // Just before now: a message stamped in this very 10 us is the receiver's to take.
  const std::uint64_t now = link::timestampFromUnixUs(wallUtime());
  guard.openSession(now > 0 ? now - 1 : 0);
}

link::AuthVerdict LogVerifier::check(const std::string& channel, const std::uint8_t* data,
                                     std::size_t size, std::int64_t receive_utime) {
  const std::uint64_t now = link::timestampFromUnixUs(receive_utime);
  const link::AuthVerdict v =
      checkLcmSignature(ring_, guard_, channel, data, size, allowedSender(ch_, channel), now);
  counters_.count(v);
  return v;
}

std::string describeAuth(const SignedBus& bus) {
  const BusCounters& c = bus.counters();
  return formatText(
      "signed links %s: %lld accepted, dropped %lld unsigned, %lld bad signature, "
      "%lld wrong sender, %lld replayed, %lld out of window, %lld undecodable; %lld not sent "
      "(no key of this node for them)",
      bus.secure() ? "on" : "OFF (--insecure)", static_cast<long long>(c.auth.accepted),
      static_cast<long long>(c.auth.unsigned_messages),
      static_cast<long long>(c.auth.bad_signature), static_cast<long long>(c.auth.wrong_sender),
      static_cast<long long>(c.auth.replayed), static_cast<long long>(c.auth.out_of_window),
      static_cast<long long>(c.decode_errors), static_cast<long long>(c.not_signable));
}

}  // namespace airtube::hil
