// A user of the installed library through pkg-config alone (no CMake): the firmware's SHA-256 of
// "abc" against the FIPS 180-2 example. Exit 0 when it matches.
#include <cstdio>
#include <cstring>

#include "airtube/firmware/crypto/sha256.hpp"

int main() {
  const char* message = "abc";
  airtube::crypto::Sha256 sha;
  sha.update(reinterpret_cast<const std::uint8_t*>(message), std::strlen(message));
  std::uint8_t digest[airtube::crypto::kSha256DigestBytes];
  sha.finish(digest);
  char hex[2 * airtube::crypto::kSha256DigestBytes + 1];
  for (std::size_t i = 0; i < sizeof digest; ++i) std::snprintf(hex + 2 * i, 3, "%02x", digest[i]);
  std::printf("pkg_config_user: sha256(abc) = %s\n", hex);
  return std::strcmp(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad") == 0
             ? 0
             : 1;
}
