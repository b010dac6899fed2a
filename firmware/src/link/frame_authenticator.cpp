#include "airtube/firmware/link/frame_authenticator.hpp"

#include "airtube/firmware/crypto/sha256.hpp"

namespace airtube::link {

AuthVerdict FrameAuthenticator::tagVerdict(const Frame& f) const {
  if (!f.is_signed) return AuthVerdict::kUnsigned;
  std::uint8_t expected[kTagBytes];
  frameTag(*key_, f, expected);
  if (!crypto::equalConstantTime(expected, f.tag, kTagBytes)) return AuthVerdict::kBadSignature;
  if (f.sender != static_cast<std::uint8_t>(peer_)) return AuthVerdict::kWrongSender;
  return AuthVerdict::kAccepted;
}

AuthVerdict FrameAuthenticator::checkTag(const Frame& f) {
  const AuthVerdict v = key_ == nullptr ? AuthVerdict::kAccepted : tagVerdict(f);
  counters_.count(v);
  return v;
}

AuthVerdict FrameAuthenticator::check(const Frame& f, std::uint64_t now_10us) {
  AuthVerdict v = AuthVerdict::kAccepted;
  if (key_ == nullptr) {
    counters_.count(v);
    return v;
  }
  v = tagVerdict(f);
  if (v == AuthVerdict::kAccepted) v = guard_.check(peer_, f.timestamp, now_10us);
  if (v == AuthVerdict::kAccepted) {
    guard_.accept(peer_, f.timestamp);
    if (f.timestamp > last_accepted_) last_accepted_ = f.timestamp;
  }
  counters_.count(v);
  return v;
}

}  // namespace airtube::link
