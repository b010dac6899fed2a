#pragma once
/// @file
/// Message signing for every link (serial frames and LCM messages), after MAVLink 2's: each
/// signed message carries its sender's id, a 48-bit timestamp that only grows (10 us units
/// since 2015-01-01 00:00 UTC), and a 6-byte tag, the first 48 bits of HMAC-SHA-256 under the
/// vehicle's 32-byte secret over the message and those fields. MAVLink hashes key + message
/// with plain SHA-256; HMAC is used here because it stays a proper MAC under length extension
/// at the same cost once the keyed states are kept (two blocks more per key, paid once).
///
/// A receiver drops and counts a message that is unsigned, whose tag is wrong, whose sender may
/// not send it, whose timestamp is not newer than the last accepted from that sender (a
/// replay) or than the opening of the receiver's session (a capture from before it started),
/// or, where the receiver has a clock, whose timestamp is more than kTimestampFutureSkew ahead
/// of it or more than kTimestampPastWindow behind it. The skew is small on purpose: a message
/// dated ahead, once accepted, makes its sender's real messages "not newer" until the clock
/// reaches it, so no accepted message can lock a sender out for longer than the skew. Nothing
/// a dropped message says is acted on. No heap.

#include <cstddef>
#include <cstdint>

#include "airtube/firmware/crypto/sha256.hpp"

namespace airtube::link {

inline constexpr std::size_t kKeyBytes = 32;
inline constexpr std::size_t kTagBytes = 6;
inline constexpr std::uint64_t kTimestampMask = (std::uint64_t{1} << 48) - 1;
/// 2015-01-01 00:00:00 UTC in Unix seconds: timestamp 0.
inline constexpr std::int64_t kTimestampEpochUnixS = 1420070400;
/// A receiver with a clock accepts timestamps at most this far ahead of its own (10 us units:
/// 1 s): clocks of one vehicle agree far better, and this is the longest a message dated ahead
/// can lock its sender out.
inline constexpr std::uint64_t kTimestampFutureSkew = 100000;
/// ... and at most this far behind it (5 s): no link of the vehicle delays a message that long,
/// so an older one is a capture played back (or a sender with a wrong clock).
inline constexpr std::uint64_t kTimestampPastWindow = 500000;

/// Sender ids are below this (the replay guard's slots).
inline constexpr std::size_t kMaxSenders = 8;

/// Who signs: the ids of the processes on the links.
enum class SenderId : std::uint8_t {
  kNone = 0,
  kSimulator = 1,
  kFlightComputer = 2,
  kBridge = 3,
  kTool = 4,             ///< launchers and test programs (never accepted by the flight processes)
  kRecorder = 5,         ///< the flight recorder: only its step acknowledgements are acted on (sim)
  kStandbyComputer = 6,  ///< the second flight computer (hot standby): a key of its own
};

/// The vehicle's secret, kept only as the two keyed hash states.
class SigningKey {
 public:
  void set(const std::uint8_t key[kKeyBytes]) {
    hmac_.setKey(key, kKeyBytes);
    set_ = true;
  }
  [[nodiscard]] bool isSet() const { return set_; }
  const crypto::HmacSha256& hmac() const { return hmac_; }

 private:
  crypto::HmacSha256 hmac_;
  bool set_ = false;
};

/// Builds one tag: begin with the key, add the signed bytes in order, finish.
class TagBuilder {
 public:
  explicit TagBuilder(const SigningKey& key) : hmac_(key.hmac()) { hmac_.begin(); }
  void add(const std::uint8_t* data, std::size_t size) { hmac_.update(data, size); }
  void addU8(std::uint8_t v) { hmac_.update(&v, 1); }
  /// The timestamp as signed: 6 bytes, little-endian.
  void addTimestamp(std::uint64_t timestamp);
  void finish(std::uint8_t tag[kTagBytes]);

 private:
  crypto::HmacSha256 hmac_;
};

/// A sender's timestamps: never the same twice, never going back, whatever the clock does.
class TimestampSource {
 public:
  /// The next timestamp given the sender's clock (10 us units; 0 for none): max(clock, last+1).
  std::uint64_t next(std::uint64_t clock_10us) {
    const std::uint64_t t = clock_10us > last_ ? clock_10us : last_ + 1;
    last_ = t & kTimestampMask;
    return last_;
  }
  /// Never issue a timestamp at or below `t` (a receiver without a clock learns the time
  /// from what it accepted, so that its own replies are newer than anything before).
  void atLeast(std::uint64_t t) {
    if (t > last_) last_ = t;
  }
  std::uint64_t last() const { return last_; }
  /// Starts again at `t` (a new session, whose peer's clock may be behind the old one's).
  void restartAt(std::uint64_t t) { last_ = t; }

 private:
  std::uint64_t last_ = 0;
};

enum class AuthVerdict : std::uint8_t {
  kAccepted,
  kUnsigned,      ///< no signature where one is required
  kBadSignature,  ///< the tag does not match: not made with this vehicle's key
  kWrongSender,   ///< a good tag, but that sender does not send this message
  kReplay,        ///< not newer than the last accepted from that sender
  kOutOfWindow,   ///< too far from the receiver's clock
};
const char* toString(AuthVerdict v);

struct AuthCounters {
  std::uint32_t accepted = 0, unsigned_messages = 0, bad_signature = 0, wrong_sender = 0,
                replayed = 0, out_of_window = 0;
  std::uint32_t dropped() const {
    return unsigned_messages + bad_signature + wrong_sender + replayed + out_of_window;
  }
  void count(AuthVerdict v);
};

/// The last accepted timestamp of each sender (one slot per SenderId value).
class ReplayGuard {
 public:
  /// kAccepted when `timestamp` is newer than the last from `sender` and than the session's
  /// opening, and, when now_10us is not 0, at most kTimestampFutureSkew ahead of it and
  /// kTimestampPastWindow behind it. Does not record: call accept() once the tag is good.
  [[nodiscard]] AuthVerdict check(SenderId sender, std::uint64_t timestamp,
                                  std::uint64_t now_10us) const;
  void accept(SenderId sender, std::uint64_t timestamp);
  /// Forget every sender (a restart of the receiver does this by itself).
  void clear();
  /// Opens the receiver's session at `opened_10us`: from now on only timestamps after it pass,
  /// from every sender, so nothing captured before the receiver started is accepted. Forgets
  /// every sender.
  void openSession(std::uint64_t opened_10us);

 private:
  static constexpr std::size_t kSlots = kMaxSenders;
  std::uint64_t last_[kSlots] = {};
  bool seen_[kSlots] = {};
  std::uint64_t session_floor_ = 0;  ///< timestamps at or below it are from before the session
};

/// Now in timestamp units from Unix microseconds (the host's clock).
inline std::uint64_t timestampFromUnixUs(std::int64_t unix_us) {
  const std::int64_t t = unix_us / 10 - kTimestampEpochUnixS * 100000;
  return t > 0 ? static_cast<std::uint64_t>(t) & kTimestampMask : 0;
}

}  // namespace airtube::link
