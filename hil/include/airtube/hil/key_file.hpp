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

#include "airtube/firmware/link/signature.hpp"

namespace airtube::hil {

struct KeyFileResult {
  bool ok = false;
  std::string error;  ///< "key file PATH: reason" when !ok
  std::uint8_t key[link::kKeyBytes] = {};
};

[[nodiscard]] KeyFileResult readKeyFile(const std::string& path);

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
  link::SigningKey key;  ///< set unless insecure
};
[[nodiscard]] bool resolveLinkSecurity(const LinkSecurityOptions& o, const char* program,
                                       LinkSecurity& out);

}  // namespace airtube::hil
