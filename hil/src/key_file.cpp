#include "airtube/hil/key_file.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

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
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(st.st_mode & 0777));
    return fail(std::string("mode ") + mode +
                " lets others read or change it; chmod 600 it (tools/keygen makes it so)");
  }
  // A key and a newline; a little more is read so that a longer file is told apart.
  char buffer[2 * link::kKeyBytes + 16];
  std::size_t size = 0;
  while (size < sizeof buffer) {
    const ssize_t n = ::read(fd, buffer + size, sizeof buffer - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail(std::string("cannot be read (") + std::strerror(errno) + ")");
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  std::string text(buffer, size);
  for (char& c : buffer) c = 0;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() != 2 * link::kKeyBytes) {
    for (char& c : text) c = 0;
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
