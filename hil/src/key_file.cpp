#include "airtube/hil/key_file.hpp"
#include "airtube/hil/diagnostic.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>

namespace airtube::hil {

void disableCoreDumps() {
  struct rlimit none {};
  ::setrlimit(RLIMIT_CORE, &none);  // the key would be in a core file of this process
}

KeyFileResult readKeyFile(const std::string& path) {
  KeyFileResult r;
  auto fail = [&](const std::string& why) {
    r.error = "key file " + path + ": " + why;
    return r;
  };
  disableCoreDumps();
  // Opened once, and everything checked on the descriptor: a check by path and an open by path
  // would race a rename between them. O_NOFOLLOW: a symbolic link is refused, not followed.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    if (errno == ELOOP) return fail("is a symbolic link; give the key file itself");
    return fail(std::string("cannot be read (") + std::strerror(errno) + ")");
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail("cannot be examined");
  if (!S_ISREG(st.st_mode)) return fail("not a regular file");
  if (st.st_uid != ::geteuid()) {
    return fail("belongs to user " + std::to_string(st.st_uid) + ", not to this program's user " +
                std::to_string(::geteuid()) + "; a key must be its user's own");
  }
  if ((st.st_mode & 077) != 0) {
    const std::string mode = formatText("%03o", static_cast<unsigned>(st.st_mode & 0777));
    return fail("mode " + mode +
                " lets others read or change it; chmod 600 it (tools/keygen makes it so)");
  }
  // A key and a newline, or a keyring of a few dozen lines; a little more than the largest is
  // read so that a longer file is told apart.
  static constexpr std::size_t kMaxBytes = 16384;
  std::string text(kMaxBytes + 1, '\0');
  std::size_t size = 0;
  while (size < text.size()) {
    const ssize_t n = ::read(fd, &text[size], text.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail(std::string("cannot be read (") + std::strerror(errno) + ")");
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  text.resize(size);
  struct Wipe {
    std::string& s;
    ~Wipe() {
      for (char& c : s) c = 0;
    }
  } wipe{text};
  if (size > kMaxBytes) return fail("longer than " + std::to_string(kMaxBytes) + " bytes");
  std::string error;
  if (text.rfind(kKeyRingHeader, 0) == 0) {
    KeyRing ring;
    if (!parseKeyRing(text, ring, error)) return fail(error);
    r.ring = std::move(ring);
    r.ok = true;
    return r;
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() != 2 * link::kKeyBytes) {
    return fail("expected one line of " + std::to_string(2 * link::kKeyBytes) +
                " hexadecimal digits (or a keyring, first line \"" + kKeyRingHeader +
                "\"), found " + std::to_string(text.size()) + " characters");
  }
  if (!parseHexKey(text, r.key, error)) return fail(error);
  r.is_master = true;
  r.ok = true;
  return r;
}

bool parseHexKey(const std::string& hex, std::uint8_t out[link::kKeyBytes], std::string& error) {
  if (hex.size() != 2 * link::kKeyBytes) {
    error = "a key is " + std::to_string(2 * link::kKeyBytes) + " hexadecimal digits, not " +
            std::to_string(hex.size());
    return false;
  }
  for (std::size_t i = 0; i < link::kKeyBytes; ++i) {
    int byte = 0;
    for (int k = 0; k < 2; ++k) {
      const char c = hex[2 * i + static_cast<std::size_t>(k)];
      if (!std::isxdigit(static_cast<unsigned char>(c))) {
        error = "character " + std::to_string(2 * i + static_cast<std::size_t>(k) + 1) +
                " is not a hexadecimal digit";
        return false;
      }
      byte = byte * 16 + (std::isdigit(static_cast<unsigned char>(c))
                              ? c - '0'
                              : std::tolower(static_cast<unsigned char>(c)) - 'a' + 10);
    }
    out[i] = static_cast<std::uint8_t>(byte);
  }
  return true;
}

bool parseKeyRing(const std::string& text, KeyRing& ring, std::string& error) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::uint8_t key[link::kKeyBytes];
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 || line.empty() || line[0] == '#') continue;  // the header; comments
    std::istringstream words(line);
    std::string kind, hex, channel;
    int sender = -1;
    words >> kind;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (kind == "serial") {
      words >> hex;
    } else if (kind == "key") {
      words >> sender >> channel >> hex;
      if (!words || sender <= 0 || static_cast<std::size_t>(sender) >= link::kMaxSenders ||
          channel.empty()) {
        error = where + "expected 'key SENDER CHANNEL HEX' with a sender id 1.." +
                std::to_string(link::kMaxSenders - 1);
        return false;
      }
    } else if (kind == "node") {
      continue;  // for people: whose ring it is
    } else {
      error = where;
      error += "unknown entry '" + kind + "' (node, serial or key)";
      return false;
    }
    std::string trailing;
    if (words >> trailing) {
      error = where;
      error += "unexpected '" + trailing + "' after the key";
      return false;
    }
    std::string hex_error;
    if (!parseHexKey(hex, key, hex_error)) {
      error = where + hex_error;
      return false;
    }
    if (kind == "serial") {
      ring.addSerial(key);
    } else {
      ring.add(static_cast<link::SenderId>(sender), channel, key);
    }
  }
  for (auto& b : key) b = 0;
  if (ring.size() == 0 && ring.serialKey() == nullptr) {
    error = "a keyring without a key";
    return false;
  }
  return true;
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
  if (k.ring) {
    out.keys = std::move(k.ring);
  } else {
    out.key.set(k.key);
    out.keys = KeyRing::fromMaster(out.key);
  }
  for (auto& b : k.key) b = 0;
  return true;
}

}  // namespace airtube::hil
