#pragma once
/// @file
/// The keys a program signs and checks LCM messages with (docs/signed-links.md "Signed links"). A
/// key per sender and channel, derived from the vehicle's master key:
///   K(sender, channel) = HMAC-SHA-256(master, "airtube lcm key" 0x00 sender 0x00 channel)
/// and one for the serial link, K(serial) = HMAC-SHA-256(master, "airtube serial key").
/// Two kinds of ring:
///  - a master ring (a key file of the master itself): every key derived on demand; a program
///    that holds it can sign as any sender (one key for every node: development and tests);
///  - a provisioned ring (a keyring file made by `tools/keygen --provision`): only the keys of
///    what its node sends and of what it receives, so a node signs as itself only, and cannot
///    forge what it only checks for a channel it does not receive.
/// Host only (std::map, std::string).

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "airtube/firmware/link/signature.hpp"

namespace airtube::hil {

class KeyRing {
 public:
  /// A master ring (the vehicle's key, as its keyed hash states).
  static KeyRing fromMaster(const link::SigningKey& master);
  /// An empty provisioned ring; add() fills it.
  KeyRing() = default;

  /// The key of `sender` on `channel` (the full channel name); null when this ring does not
  /// hold it.
  [[nodiscard]] const link::SigningKey* key(link::SenderId sender,
                                            const std::string& channel) const;
  /// The serial link's key; null when this ring does not hold it.
  [[nodiscard]] const link::SigningKey* serialKey() const;
  [[nodiscard]] bool isMaster() const { return master_.has_value(); }
  /// Provisioned rings: holds `key` for (sender, channel) / for the serial link.
  void add(link::SenderId sender, const std::string& channel,
           const std::uint8_t key[link::kKeyBytes]);
  void addSerial(const std::uint8_t key[link::kKeyBytes]);
  /// Keys added to a provisioned ring.
  [[nodiscard]] std::size_t size() const { return count_; }

  /// The derivations (for tools/keygen's provisioning and the tests).
  static void deriveChannelKey(const link::SigningKey& master, link::SenderId sender,
                               const std::string& channel, std::uint8_t out[link::kKeyBytes]);
  static void deriveSerialKey(const link::SigningKey& master, std::uint8_t out[link::kKeyBytes]);

 private:
  std::optional<link::SigningKey> master_;
  /// channel -> the key of each sender on it (by SenderId): all of a provisioned ring; a master
  /// ring's derived ones, cached. std::less<> finds a channel without copying its name.
  using SenderKeys = std::array<std::optional<link::SigningKey>, link::kMaxSenders>;
  mutable std::map<std::string, SenderKeys, std::less<>> keys_;
  std::size_t count_ = 0;  ///< keys added (provisioned rings)
  std::optional<link::SigningKey> serial_;
};

}  // namespace airtube::hil
