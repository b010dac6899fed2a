#pragma once
/// @file
/// The vehicle's link key on the host: a file of 64 hexadecimal digits (32 bytes) and a newline,
/// made by tools/keygen. Opened once (O_NOFOLLOW) and judged on the open descriptor (fstat), so
/// that no rename between a check and the read can hand over another file. Refused, with the
/// reason and never the contents, when it is missing, a symbolic link, not a regular file, not
/// owned by the program's user, readable or writable by group or others, or not exactly one key.
/// Reading a key turns off core dumps of the process first (the key would be in them).

#include <cstdint>
#include <string>

#include <optional>

#include "airtube/firmware/link/signature.hpp"
#include "airtube/hil/key_ring.hpp"

namespace airtube::hil {

struct KeyFileResult {
  bool ok = false;
  std::string error;  ///< "key file PATH: reason" when !ok
  /// A master key file: the key (every key of the vehicle derives from it).
  bool is_master = false;
  std::uint8_t key[link::kKeyBytes] = {};
  /// A keyring file (tools/keygen --provision): the keys of one node.
  std::optional<KeyRing> ring;
};

[[nodiscard]] KeyFileResult readKeyFile(const std::string& path);

/// The first line of a keyring file. Then one entry a line: `node NAME` (for people),
/// `serial HEX` (the serial link's key), `key SENDER CHANNEL HEX` (that sender's key on that
/// channel, the full channel name); `#` starts a comment line.
inline constexpr const char* kKeyRingHeader = "airtube-keyring 1";
/// 64 hexadecimal digits into a key; false, with the reason, otherwise.
[[nodiscard]] bool parseHexKey(const std::string& hex, std::uint8_t out[link::kKeyBytes],
                               std::string& error);
/// A keyring file's text (header included) into `ring`; false, with "line N: reason".
[[nodiscard]] bool parseKeyRing(const std::string& text, KeyRing& ring, std::string& error);

/// No core file for this process from now on (RLIMIT_CORE 0): every program that holds a key.
void disableCoreDumps();

/// The security of a program's links from its --key-file / --insecure options: exactly one must
/// be given. Prints the reason to stderr and returns false when the options are wrong.
struct LinkSecurityOptions {
  std::string key_file;
  bool insecure = false;
};
struct LinkSecurity {
  bool insecure = false;
  link::SigningKey key;         ///< the master key, when the file was one (the report's check)
  std::optional<KeyRing> keys;  ///< set unless insecure: the master's ring, or a node's ring
};
[[nodiscard]] bool resolveLinkSecurity(const LinkSecurityOptions& o, const char* program,
                                       LinkSecurity& out);

/// The keys to hand to the nodes: null for an insecure run.
[[nodiscard]] inline const KeyRing* keysOrNull(const LinkSecurity& s) {
  return s.insecure || !s.keys ? nullptr : &*s.keys;
}

}  // namespace airtube::hil
