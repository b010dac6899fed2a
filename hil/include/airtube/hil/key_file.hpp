#pragma once
/// @file
/// The vehicle's link key on the host: a file of 64 hexadecimal digits (32 bytes) and a newline,
/// made by tools/keygen. Refused, with the reason and never the contents, when it is missing,
/// not a regular file, readable or writable by group or others, or not exactly one key.

#include <cstdint>
#include <string>

#include "airtube/firmware/link/signature.hpp"

namespace airtube::hil {

struct KeyFileResult {
  bool ok = false;
  std::string error;  ///< "key file PATH: reason" when !ok
  std::uint8_t key[link::kKeyBytes] = {};
};

KeyFileResult readKeyFile(const std::string& path);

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
bool resolveLinkSecurity(const LinkSecurityOptions& o, const char* program, LinkSecurity& out);

}  // namespace airtube::hil
