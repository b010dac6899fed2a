#include "airtube/hil/key_file.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>

namespace airtube::hil {

KeyFileResult readKeyFile(const std::string& path) {
  KeyFileResult r;
  auto fail = [&](const std::string& why) {
    r.error = "key file " + path + ": " + why;
    return r;
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return fail("cannot be read (does it exist?)");
  if (!S_ISREG(st.st_mode)) return fail("not a regular file");
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(st.st_mode & 0777));
    return fail(std::string("mode ") + mode +
                " lets others read or change it; chmod 600 it (tools/keygen makes it so)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot be opened");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() != 2 * link::kKeyBytes) {
    return fail("expected one line of " + std::to_string(2 * link::kKeyBytes) +
                " hexadecimal digits, found " + std::to_string(text.size()) + " characters");
  }
  for (std::size_t i = 0; i < link::kKeyBytes; ++i) {
    int byte = 0;
    for (int k = 0; k < 2; ++k) {
      const char c = text[2 * i + static_cast<std::size_t>(k)];
      if (!std::isxdigit(static_cast<unsigned char>(c))) {
        return fail("character " + std::to_string(2 * i + static_cast<std::size_t>(k) + 1) +
                    " is not a hexadecimal digit");
      }
      byte = byte * 16 + (std::isdigit(static_cast<unsigned char>(c))
                              ? c - '0'
                              : std::tolower(static_cast<unsigned char>(c)) - 'a' + 10);
    }
    r.key[i] = static_cast<std::uint8_t>(byte);
  }
  for (char& c : text) c = 0;
  r.ok = true;
  return r;
}

bool resolveLinkSecurity(const LinkSecurityOptions& o, const char* program, LinkSecurity& out) {
  if (o.insecure && !o.key_file.empty()) {
    std::cerr << program << ": --key-file and --insecure together: choose one\n";
    return false;
  }
  if (o.insecure) {
    out.insecure = true;
    std::cerr << program
              << ": INSECURE: links unsigned (--insecure); any process on the network can "
                 "command this vehicle\n";
    return true;
  }
  if (o.key_file.empty()) {
    std::cerr << program
              << ": no --key-file given (make one with tools/keygen), and no --insecure\n";
    return false;
  }
  KeyFileResult k = readKeyFile(o.key_file);
  if (!k.ok) {
    std::cerr << program << ": " << k.error << "\n";
    return false;
  }
  out.key.set(k.key);
  for (auto& b : k.key) b = 0;
  return true;
}

}  // namespace airtube::hil
