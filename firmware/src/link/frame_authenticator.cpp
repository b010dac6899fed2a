#include "airtube/firmware/link/frame_authenticator.hpp"

#include "airtube/firmware/crypto/sha256.hpp"

namespace airtube::link {

AuthVerdict FrameAuthenticator::check(const Frame& f, std::uint64_t now_10us) {
  AuthVerdict v = AuthVerdict::kAccepted;
  if (key_ == nullptr) {
    counters_.count(v);
    return v;
  }
  std::uint8_t expected[kTagBytes];
  if (!f.is_signed) {
    v = AuthVerdict::kUnsigned;
  } else {
    frameTag(*key_, f, expected);
    if (!crypto::equalConstantTime(expected, f.tag, kTagBytes)) {
      v = AuthVerdict::kBadSignature;
    } else if (f.sender != static_cast<std::uint8_t>(peer_)) {
      v = AuthVerdict::kWrongSender;
    } else {
      v = guard_.check(peer_, f.timestamp, now_10us);
    }
  }
  if (v == AuthVerdict::kAccepted) {
    guard_.accept(peer_, f.timestamp);
    if (f.timestamp > last_accepted_) last_accepted_ = f.timestamp;
  }
  counters_.count(v);
  return v;
}

}  // namespace airtube::link
