#pragma once
/// @file
/// The signature check of received serial frames: one object per receiving end. With a key,
/// only signed frames with a good tag, from the one peer allowed, newer than the last from it
/// (and, on a receiver with a clock, inside the window) pass; everything else is dropped and
/// counted by reason. Without a key (an explicit insecure run) every frame passes and the
/// counters say so. No heap.

#include <cstdint>

#include "airtube/firmware/link/serial_frame.hpp"
#include "airtube/firmware/link/signature.hpp"

namespace airtube::link {

class FrameAuthenticator {
 public:
  /// `key` null: insecure (frames are not checked). `peer`: the only sender accepted.
  void configure(const SigningKey* key, SenderId peer) {
    key_ = key != nullptr && key->isSet() ? key : nullptr;
    peer_ = peer;
    guard_.clear();
  }
  [[nodiscard]] bool secure() const { return key_ != nullptr; }
  /// now_10us: the receiver's clock in timestamp units, 0 when it has none.
  [[nodiscard]] AuthVerdict check(const Frame& f, std::uint64_t now_10us);
  /// The tag and the sender only, not the timestamps (a session's opening, whose freshness is
  /// its number, not its time). Counted like check().
  [[nodiscard]] AuthVerdict checkTag(const Frame& f);
  /// A new session from `opened_10us` on: every sender forgotten, only later frames accepted.
  void openSession(std::uint64_t opened_10us) {
    guard_.openSession(opened_10us);
    last_accepted_ = opened_10us;
  }
  const AuthCounters& counters() const { return counters_; }
  /// The newest timestamp accepted (a receiver without a clock stamps its replies after it).
  std::uint64_t lastAccepted() const { return last_accepted_; }

 private:
  /// kUnsigned, kBadSignature, kWrongSender or kAccepted.
  [[nodiscard]] AuthVerdict tagVerdict(const Frame& f) const;

  const SigningKey* key_ = nullptr;
  SenderId peer_ = SenderId::kNone;
  ReplayGuard guard_;
  AuthCounters counters_;
  std::uint64_t last_accepted_ = 0;
};

}  // namespace airtube::link
