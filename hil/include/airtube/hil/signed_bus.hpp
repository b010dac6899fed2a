#pragma once
/// @file
/// Signing and checking of LCM messages (docs/signed-links.md "Signed links"). Every airtube
/// message ends with an `auth` signature_t, so the tag is the last 6 bytes of its encoding; it
/// covers the channel name, a zero byte and every byte before it, so a message cannot be moved to
/// another channel either. The log keeps the signed bytes: it stays decodable and checkable.
///
/// One SignedBus per role a process speaks for (its SenderId). receive() is the only way in:
/// undecodable, unsigned, badly signed, wrong-sender, replayed and out-of-window messages are
/// dropped and counted, and the caller never sees them.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <optional>
#include <string>
#include <vector>

#include "airtube/firmware/link/signature.hpp"
#include "airtube/firmware/version.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/key_ring.hpp"
#include "airtube/hil/lcm_bus.hpp"

namespace airtube::hil {

/// The tag of one encoded message on `channel` (the encoding's last 6 bytes are not covered).
void lcmTag(const link::SigningKey& key, const std::string& channel, const std::uint8_t* data,
            std::size_t size, std::uint8_t tag[link::kTagBytes]);

/// Checks an encoded message's tag (its last 6 bytes) under `key`.
[[nodiscard]] bool lcmTagValid(const link::SigningKey& key, const std::string& channel,
                               const std::uint8_t* data, std::size_t size);

/// The signature fields of an encoded message, read from its last 15 bytes (sender, timestamp
/// big-endian as LCM encodes it, tag); false when it is too short to hold them.
[[nodiscard]] bool readSignature(const std::uint8_t* data, std::size_t size, std::int8_t& sender,
                                 std::int64_t& timestamp);

/// The one sender allowed on each airtube channel (kNone for a channel of no airtube role).
link::SenderId allowedSender(const Channels& ch, const std::string& channel);

/// The one check of a received message's signature: unsigned, sender (`from`, the one sender
/// of the channel; kNone accepts no sender), the tag under that sender's key for the channel
/// from `ring` (a ring without it: wrong sender, as this receiver takes nothing from it there),
/// then the sender's timestamps through `guard`, with the receiver's clock `now_10us` (0: none,
/// order only). Records the timestamp when accepted.
[[nodiscard]] link::AuthVerdict checkLcmSignature(const KeyRing& ring, link::ReplayGuard& guard,
                                                  const std::string& channel,
                                                  const std::uint8_t* data, std::size_t size,
                                                  link::SenderId from, std::uint64_t now_10us);

/// Checks a recorded message as its receivers did (an LCM log): signature, sender, timestamps
/// that only grow per sender, and the same window, with the log's time of reception as the
/// clock (so a capture of an earlier run in the log is out of the window). For airtube-report
/// and the tests.
class LogVerifier {
 public:
  /// The vehicle's master key (every key derived from it), or a ring that holds all.
  LogVerifier(const link::SigningKey& master, const Channels& ch)
      : ring_(KeyRing::fromMaster(master)), ch_(ch) {}
  LogVerifier(const KeyRing& ring, const Channels& ch) : ring_(ring), ch_(ch) {}
  /// receive_utime: the log event's time of reception (Unix us).
  [[nodiscard]] link::AuthVerdict check(const std::string& channel, const std::uint8_t* data,
                                        std::size_t size, std::int64_t receive_utime);
  const link::AuthCounters& counters() const { return counters_; }

 private:
  KeyRing ring_;
  Channels ch_;
  link::ReplayGuard guard_;
  link::AuthCounters counters_;
};

/// Opens a receiver's session now (docs/signed-links.md "Signed links"): nothing stamped before its
/// start is accepted afterwards. Nothing was sent to it before it listened, so whatever is older is
/// a capture played back (a sender whose clock is behind by d is refused for its first d).
void openSessionNow(link::ReplayGuard& guard);

struct BusCounters {
  std::int64_t decode_errors = 0;  ///< truncated, wrong type, trailing bytes
  std::int64_t not_signable = 0;   ///< publishes refused: the ring has no key for them
  link::AuthCounters auth;
  std::int64_t dropped() const { return decode_errors + auth.dropped(); }
};

class SignedBus {
 public:
  /// `ring` null: an explicit insecure run (nothing signed, nothing checked). The receiver's
  /// session opens here: see openSessionNow().
  SignedBus(lcm::LCM& lcm, const KeyRing* ring, link::SenderId self)
      : lcm_(lcm), ring_(ring), self_(self) {
    openSessionNow(guard_);
  }
  /// With the vehicle's master key (every key derived from it); null: insecure.
  SignedBus(lcm::LCM& lcm, const link::SigningKey* master, link::SenderId self)
      : lcm_(lcm), self_(self) {
    if (master != nullptr && master->isSet()) {
      owned_ = KeyRing::fromMaster(*master);
      ring_ = &*owned_;
    }
    openSessionNow(guard_);
  }
  /// Insecure (nothing signed, nothing checked).
  SignedBus(lcm::LCM& lcm, std::nullptr_t, link::SenderId self)
      : SignedBus(lcm, static_cast<const KeyRing*>(nullptr), self) {}
  SignedBus(const SignedBus&) = delete;
  SignedBus& operator=(const SignedBus&) = delete;

  [[nodiscard]] bool secure() const { return ring_ != nullptr; }
  lcm::LCM& lcm() { return lcm_; }

  /// Signs `msg` (its auth field is overwritten) with this sender's key for the channel, and
  /// publishes it. A ring without that key (a node provisioned for other channels) publishes
  /// nothing and counts it.
  template <typename Msg>
  void publish(const std::string& channel, Msg msg) {
    msg.auth = {};
    const link::SigningKey* key = ring_ != nullptr ? ring_->key(self_, channel) : nullptr;
    if (ring_ != nullptr && key == nullptr) {
      ++counters_.not_signable;
      return;
    }
    if (key != nullptr) {
      msg.auth.sender = static_cast<std::int8_t>(self_);
      msg.auth.timestamp =
          static_cast<std::int64_t>(timestamps_.next(link::timestampFromUnixUs(wallUtime())));
    }
    const int size = msg.getEncodedSize();
    buffer_.resize(static_cast<std::size_t>(size));
    if (msg.encode(buffer_.data(), 0, size) != size) return;
    if (key != nullptr) {
      lcmTag(*key, channel, buffer_.data(), buffer_.size(),
             buffer_.data() + buffer_.size() - link::kTagBytes);
    }
    lcm_.publish(channel, buffer_.data(), static_cast<unsigned>(size));
  }

  /// Decodes and checks a received message; true only when it may be acted on. `from` is the
  /// one sender allowed on this channel.
  template <typename Msg>
  [[nodiscard]] bool receive(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
                             link::SenderId from, Msg& out) {
    Msg m;
    if (!decodeChecked(rbuf, m)) {
      ++counters_.decode_errors;
      return false;
    }
    const link::AuthVerdict v =
        ring_ == nullptr
            ? link::AuthVerdict::kAccepted
            : checkLcmSignature(*ring_, guard_, channel,
                                static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size, from,
                                link::timestampFromUnixUs(wallUtime()));
    counters_.auth.count(v);
    if (v != link::AuthVerdict::kAccepted) return false;
    out = m;
    return true;
  }

  const BusCounters& counters() const { return counters_; }

 private:
  lcm::LCM& lcm_;
  std::optional<KeyRing> owned_;  ///< the master's ring, when built from the master key
  const KeyRing* ring_ = nullptr;
  link::SenderId self_;
  link::TimestampSource timestamps_;
  link::ReplayGuard guard_;
  BusCounters counters_;
  std::vector<std::uint8_t> buffer_;
};

/// "signed links on: dropped 0 unsigned, ..." for the programs' summaries.
std::string describeAuth(const SignedBus& bus);

/// Writes this build's version (firmware/version.hpp) into the heartbeat, NUL-padded.
inline void stampSoftwareVersion(airtube::heartbeat_t& hb) {
  static_assert(sizeof(firmware::kVersion) <= sizeof(hb.software_version),
                "the version does not fit the heartbeat's field");
  std::fill(std::begin(hb.software_version), std::end(hb.software_version), std::int8_t{0});
  std::copy(std::begin(firmware::kVersion), std::end(firmware::kVersion) - 1,
            std::begin(hb.software_version));
}

/// The version a heartbeat carries ("" if it carries none).
[[nodiscard]] inline std::string softwareVersion(const airtube::heartbeat_t& hb) {
  const auto* begin = reinterpret_cast<const char*>(hb.software_version);
  return {begin, std::find(begin, begin + sizeof(hb.software_version), '\0')};
}

/// Publishes one heartbeat of `process` (seq is the sender's counter, advanced here), with the
/// bus's security and its count of messages dropped for their signature, plus `also_dropped`
/// (a process speaking for another link too: the serial bridge for the board).
inline void publishHeartbeat(SignedBus& bus, const std::string& channel, Process process,
                             ProcessState state, std::int64_t utime, std::int64_t& seq,
                             std::int64_t boot_id, std::int64_t also_dropped = 0) {
  airtube::heartbeat_t hb{};
  hb.utime = utime;
  hb.wall_utime = wallUtime();
  hb.seq = seq++;
  hb.process = static_cast<std::int8_t>(process);
  hb.state = static_cast<std::int8_t>(state);
  hb.boot_id = boot_id;
  hb.auth_dropped = bus.counters().auth.dropped() + also_dropped;
  hb.security = bus.secure() ? 0 : 1;
  stampSoftwareVersion(hb);
  bus.publish(channel, hb);
}

}  // namespace airtube::hil
