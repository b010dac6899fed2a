#include "airtube/firmware/link/signature.hpp"

namespace airtube::link {

void TagBuilder::addTimestamp(std::uint64_t timestamp) {
  std::uint8_t b[6];
  for (int i = 0; i < 6; ++i) b[i] = static_cast<std::uint8_t>(timestamp >> (8 * i));
  hmac_.update(b, sizeof b);
}

void TagBuilder::finish(std::uint8_t tag[kTagBytes]) {
  std::uint8_t mac[crypto::kSha256DigestBytes];
  hmac_.finish(mac);
  for (std::size_t i = 0; i < kTagBytes; ++i) tag[i] = mac[i];
}

const char* toString(AuthVerdict v) {
  switch (v) {
    case AuthVerdict::kAccepted:
      return "accepted";
    case AuthVerdict::kUnsigned:
      return "unsigned";
    case AuthVerdict::kBadSignature:
      return "bad signature";
    case AuthVerdict::kWrongSender:
      return "wrong sender";
    case AuthVerdict::kReplay:
      return "replayed";
    case AuthVerdict::kOutOfWindow:
      return "out of the time window";
  }
  return "?";
}

void AuthCounters::count(AuthVerdict v) {
  switch (v) {
    case AuthVerdict::kAccepted:
      ++accepted;
      break;
    case AuthVerdict::kUnsigned:
      ++unsigned_messages;
      break;
    case AuthVerdict::kBadSignature:
      ++bad_signature;
      break;
    case AuthVerdict::kWrongSender:
      ++wrong_sender;
      break;
    case AuthVerdict::kReplay:
      ++replayed;
      break;
    case AuthVerdict::kOutOfWindow:
      ++out_of_window;
      break;
  }
}

AuthVerdict ReplayGuard::check(SenderId sender, std::uint64_t timestamp,
                               std::uint64_t now_10us) const {
  const auto slot = static_cast<std::size_t>(sender);
  if (slot >= kSlots) return AuthVerdict::kWrongSender;
  if (now_10us != 0) {
    if (timestamp > now_10us && timestamp - now_10us > kTimestampFutureSkew) {
      return AuthVerdict::kOutOfWindow;
    }
    if (now_10us > timestamp && now_10us - timestamp > kTimestampPastWindow) {
      return AuthVerdict::kOutOfWindow;
    }
  }
  if (timestamp <= session_floor_) return AuthVerdict::kReplay;
  if (seen_[slot] && timestamp <= last_[slot]) return AuthVerdict::kReplay;
  return AuthVerdict::kAccepted;
}

void ReplayGuard::accept(SenderId sender, std::uint64_t timestamp) {
  const auto slot = static_cast<std::size_t>(sender);
  if (slot >= kSlots) return;
  seen_[slot] = true;
  last_[slot] = timestamp;
}

void ReplayGuard::openSession(std::uint64_t opened_10us) {
  clear();
  session_floor_ = opened_10us;
}

void ReplayGuard::clear() {
  for (std::size_t i = 0; i < kSlots; ++i) {
    seen_[i] = false;
    last_[i] = 0;
  }
}

}  // namespace airtube::link
