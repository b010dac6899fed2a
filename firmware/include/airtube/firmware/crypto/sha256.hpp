#pragma once
/// @file
/// SHA-256 (FIPS 180-4) and HMAC-SHA-256 (RFC 2104), incremental, for the signed links.
/// No heap, no tables built at run time; every loop has a fixed bound. The HMAC keeps the
/// hash states after the inner and outer key blocks, so that signing a message costs the
/// message's own blocks plus one block of the outer hash, not the key's two blocks again.

#include <cstddef>
#include <cstdint>

namespace airtube::crypto {

inline constexpr std::size_t kSha256DigestBytes = 32;
inline constexpr std::size_t kSha256BlockBytes = 64;

class Sha256 {
 public:
  Sha256() { reset(); }
  void reset();
  void update(const std::uint8_t* data, std::size_t size);
  /// Writes the 32-byte digest; the object must be reset() before it hashes again.
  void finish(std::uint8_t digest[kSha256DigestBytes]);

 private:
  void compress(const std::uint8_t block[kSha256BlockBytes]);
  std::uint32_t h_[8] = {};
  std::uint8_t buffer_[kSha256BlockBytes] = {};
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

/// HMAC-SHA-256 with a fixed key: setKey() once, then begin/update/finish per message.
class HmacSha256 {
 public:
  /// Any key length (RFC 2104: a key longer than a block is hashed first).
  void setKey(const std::uint8_t* key, std::size_t size);
  void begin() { inner_ = inner_keyed_; }
  void update(const std::uint8_t* data, std::size_t size) { inner_.update(data, size); }
  void finish(std::uint8_t mac[kSha256DigestBytes]);

 private:
  Sha256 inner_keyed_, outer_keyed_;  ///< the states after (key ^ ipad) and (key ^ opad)
  Sha256 inner_;
};

/// Compares two byte strings in time that does not depend on where they differ.
[[nodiscard]] bool equalConstantTime(const std::uint8_t* a, const std::uint8_t* b,
                                     std::size_t size);

}  // namespace airtube::crypto
