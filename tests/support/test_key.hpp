#pragma once
// The link key of the in-process LCM and serial tests (a fixed test key; the programs read
// theirs from a key file).
#include "airtube/firmware/link/signature.hpp"

namespace airtube::test {

inline const link::SigningKey& testKey() {
  static const link::SigningKey key = [] {
    link::SigningKey k;
    std::uint8_t bytes[link::kKeyBytes];
    for (std::size_t i = 0; i < link::kKeyBytes; ++i)
      bytes[i] = static_cast<std::uint8_t>(7 * i + 1);
    k.set(bytes);
    return k;
  }();
  return key;
}

/// A key of the bytes first, first + 1, ..., first + 31 (the tests' vectors use them).
inline link::SigningKey keyCounting(std::uint8_t first) {
  std::uint8_t bytes[link::kKeyBytes];
  for (std::size_t i = 0; i < link::kKeyBytes; ++i) bytes[i] = static_cast<std::uint8_t>(first + i);
  link::SigningKey k;
  k.set(bytes);
  return k;
}

/// A key that is not the vehicle's (a rogue's).
inline const link::SigningKey& otherKey() {
  static const link::SigningKey key = [] {
    link::SigningKey k;
    std::uint8_t bytes[link::kKeyBytes] = {};
    bytes[0] = 0x55;
    k.set(bytes);
    return k;
  }();
  return key;
}

}  // namespace airtube::test
